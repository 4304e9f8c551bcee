#include "case_spec.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/input_error.hpp"
#include "core/numbers.hpp"
#include "core/text_file.hpp"
#include "optimizer/job.hpp"
#include "optimizer/workpiece_set.hpp"

namespace deburr {

namespace {

// "Be1, Be2, ... and x1_init".
std::string per_workpiece_names() {
  const std::vector<const SettingField*> fields = per_workpiece_fields();
  std::string list;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) list += i + 1 == fields.size() ? " and " : ", ";
    list += fields[i]->name;
  }
  return list;
}

// The position of setting `name` in the settings table.
std::ptrdiff_t table_index(const std::string& name) {
  const auto fields = setting_fields();
  return std::find_if(fields.begin(), fields.end(),
                      [&](const SettingField& field) { return field.name == name; }) -
         fields.begin();
}

// The seed and index a stored drawn case holds: a seed's whole number and
// a workpiece's index in a set.
DrawnFrom drawn_from_json(const nlohmann::json& drawn, const std::string& case_name) {
  const auto whole = [&](const char* key, std::uint64_t max) {
    const nlohmann::json* value = drawn.is_object() && drawn.contains(key) ? &drawn[key] : nullptr;
    if (value == nullptr || !value->is_number_unsigned() || value->get<std::uint64_t>() > max) {
      throw InputError(
          fmt::format("case {}'s drawn {} is not a whole number in [0, {}]", case_name, key, max));
    }
    return value->get<std::uint64_t>();
  };
  return {whole("seed", kMaxSeed), whole("index", kMaxWorkpieces - 1)};
}

}  // namespace

const SettingField& per_workpiece_field(std::string_view name) {
  const SettingField* field = find_setting(name);
  if (field == nullptr) {
    throw InputError("unknown setting '" + std::string(name) +
                     "': run 'deburr settings' for the list of names");
  }
  if (!field->per_workpiece) {
    throw InputError("setting '" + std::string(name) +
                     "' cannot differ per workpiece; the ones that can are " +
                     per_workpiece_names());
  }
  return *field;
}

Settings with_own_settings(const Settings& base, std::span<const SettingValue> own) {
  Settings settings = base;
  for (const SettingValue& setting : own) {
    per_workpiece_field(setting.name);
    apply_setting(settings, setting.name, format_number(setting.value));
  }
  settings.validate();
  return settings;
}

CaseSpec case_spec(const std::string& name, const std::filesystem::path& base_dir) {
  for (std::string_view builtin : builtin_case_names()) {
    if (builtin == name) return {name, "", {}};
  }
  std::filesystem::path path =
      std::filesystem::path(name).is_absolute() ? std::filesystem::path(name) : base_dir / name;
  std::error_code error;  // a name too long for a path is no file either
  if (!std::filesystem::exists(path, error)) {
    throw InputError("unknown case '" + name +
                     "': use case1, case2, case3 or the path of a profile CSV file");
  }
  return {name, read_text_file(path, "profile"), {}};
}

std::string case_label(const CaseSpec& spec) {
  if (!spec.label.empty()) return spec.label;
  if (spec.settings.empty()) return spec.name;
  std::string own;
  for (const SettingValue& setting : spec.settings) {
    own += (own.empty() ? "" : ", ") + setting.name + "=" + format_number(setting.value);
  }
  return spec.name + " (" + own + ")";
}

std::vector<std::string> case_labels(std::span<const CaseSpec> cases) {
  std::vector<std::string> labels;
  for (const CaseSpec& c : cases) labels.push_back(case_label(c));
  return labels;
}

void set_case_setting(CaseSpec& spec, const std::string& name, double value) {
  const std::string where = "case '" + spec.name + "': ";
  try {
    per_workpiece_field(name);
  } catch (const InputError& e) {
    throw InputError(where + e.what());
  }
  const auto has_name = [&](const SettingValue& s) { return s.name == name; };
  if (std::any_of(spec.settings.begin(), spec.settings.end(), has_name)) {
    throw InputError(where + "setting '" + name + "' is given twice");
  }
  Settings checked;
  try {
    apply_setting(checked, name, format_number(value));
  } catch (const InputError& e) {
    throw InputError(where + e.what());
  }
  const auto at =
      std::find_if(spec.settings.begin(), spec.settings.end(),
                   [&](const SettingValue& s) { return table_index(s.name) > table_index(name); });
  spec.settings.insert(at, {name, value});
}

Settings case_settings(const Settings& job_settings, const CaseSpec& spec) {
  return with_own_settings(job_settings, spec.settings);
}

Case make_case(const CaseSpec& spec, const Settings& settings) {
  Case c = spec.profile_csv.empty() ? make_builtin_case(spec.name, settings)
                                    : parse_profile_case(spec.profile_csv, spec.name, settings);
  c.name = case_label(spec);
  return c;
}

nlohmann::json case_to_json(const CaseSpec& spec) {
  nlohmann::json entry = {{"name", spec.name}};
  if (!spec.profile_csv.empty()) entry["profile_csv"] = spec.profile_csv;
  for (const SettingValue& setting : spec.settings) entry["settings"][setting.name] = setting.value;
  if (!spec.label.empty()) entry["label"] = spec.label;
  if (spec.drawn) entry["drawn"] = {{"seed", spec.drawn->seed}, {"index", spec.drawn->index}};
  return entry;
}

CaseSpec case_from_json(const nlohmann::json& entry) {
  if (!entry.is_object() || !entry.contains("name") || !entry["name"].is_string()) {
    throw InputError("a case has no name");
  }
  CaseSpec spec{entry["name"].get<std::string>(), "", {}};
  if (entry.contains("profile_csv")) {
    if (!entry["profile_csv"].is_string()) {
      throw InputError("case " + spec.name + "'s profile is not a string");
    }
    spec.profile_csv = entry["profile_csv"].get<std::string>();
  }
  if (entry.contains("label")) {
    if (!entry["label"].is_string())
      throw InputError("case " + spec.name + "'s label is not a string");
    spec.label = entry["label"].get<std::string>();
  }
  if (entry.contains("settings")) {
    const nlohmann::json& own = entry["settings"];
    if (!own.is_object()) throw InputError("case " + spec.name + "'s settings are not an object");
    for (const auto& [name, value] : own.items()) {
      if (!value.is_number()) {
        throw InputError("case " + spec.name + "'s setting " + name + " is not a number");
      }
      set_case_setting(spec, name, value.get<double>());
    }
  }
  if (entry.contains("drawn")) spec.drawn = drawn_from_json(entry["drawn"], spec.name);
  return spec;
}

}  // namespace deburr
