#include "workpiece_set.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <system_error>

#include "core/burr_case.hpp"
#include "core/input_error.hpp"
#include "core/numbers.hpp"
#include "core/text_file.hpp"
#include "optimizer/job.hpp"
#include "optimizer/toml_text.hpp"
#include "optimizer/workpiece_generator.hpp"

namespace deburr {

namespace {

// A name is a file name too (<name>.csv, and a temporary beside it).
constexpr std::size_t kMaxNameLength = 200;

// The position of a per-workpiece setting in the settings table's order.
std::size_t order_of(const SettingField& field) {
  const std::vector<const SettingField*> fields = per_workpiece_fields();
  return static_cast<std::size_t>(std::find(fields.begin(), fields.end(), &field) - fields.begin());
}

// Whether a workpiece's name may hold `c`.
bool name_character(unsigned char c) {
  return std::isalnum(c) != 0 || c == '.' || c == '_' || c == '-';
}

void check_name(const std::string& name) {
  const bool plain = std::all_of(name.begin(), name.end(), name_character);
  if (name.empty() || !plain || name.front() == '.') {
    throw InputError("workpiece name '" + name +
                     "' must be letters, digits, '.', '_' and '-', not starting with '.': it "
                     "names the workpiece's CSV file");
  }
  if (name.size() > kMaxNameLength) {
    throw InputError(fmt::format("workpiece name '{}...' is longer than {} characters",
                                 name.substr(0, 20), kMaxNameLength));
  }
}

// The workpiece name a case called `case_name` is given (workpieces_of_cases()),
// room left for a suffix that tells it from a name given already.
std::string name_of_case(const std::string& case_name) {
  std::filesystem::path path(case_name);
  if (path.extension() == ".csv") path.replace_extension();
  std::string name;
  for (const std::filesystem::path& part : path.relative_path()) {
    if (part.empty() || part == "." || part == "..") continue;
    name += (name.empty() ? "" : "-") + part.string();
  }
  if (name.empty()) return "workpiece";
  for (char& c : name) {
    if (!name_character(static_cast<unsigned char>(c))) c = '_';
  }
  if (name.front() == '.') name.front() = '_';
  constexpr std::size_t kSuffixRoom = 6;  // "-10000"
  return name.substr(0, kMaxNameLength - kSuffixRoom);
}

void check_family(const std::string& family) {
  if (family.empty() || parse_enum<Family>(family)) return;
  throw InputError(unknown_name("family", family, enum_name_list<Family>()) +
                   " (or left out, for a hand-written workpiece)");
}

// Throws unless `text` is a profile core/burr_case.hpp reads (its errors
// name `source` and the line).
void check_profile(const std::string& text, const std::string& source) {
  if (!is_utf8(text)) {
    throw InputError("profile '" + source + "' is not UTF-8 text: save it as UTF-8");
  }
  parse_profile_case(text, source, Settings{});
}

// Throws unless `setting` is a per-workpiece setting within its range.
void check_setting(const SettingValue& setting) {
  per_workpiece_field(setting.name);
  Settings scratch;
  apply_setting(scratch, setting.name, format_number(setting.value));
}

// Throws unless `settings` are valid and each comes once, in the settings
// table's order (as the manifest reads them back).
void check_settings(const std::vector<SettingValue>& settings) {
  for (std::size_t i = 0; i < settings.size(); ++i) {
    check_setting(settings[i]);
    if (i > 0 && order_of(per_workpiece_field(settings[i].name)) <=
                     order_of(per_workpiece_field(settings[i - 1].name))) {
      throw InputError("setting '" + settings[i].name + "' follows '" + settings[i - 1].name +
                       "': a workpiece gives each setting once, in the order of "
                       "'deburr settings'");
    }
  }
}

void check_set(std::span<const WorkpieceSpec> specs) {
  if (specs.empty()) throw InputError("a workpiece set needs at least one workpiece");
  if (specs.size() > static_cast<std::size_t>(kMaxWorkpieces)) {
    throw InputError(
        fmt::format("a set holds at most {} workpieces, not {}", kMaxWorkpieces, specs.size()));
  }
  std::set<std::string> names;
  for (const WorkpieceSpec& spec : specs) {
    check_name(spec.name);
    if (!names.insert(spec.name).second) {
      throw InputError("workpiece name '" + spec.name + "' is given twice: names must be unique");
    }
    try {
      check_family(spec.family);
      check_settings(spec.settings);
      check_profile(spec.profile_csv, spec.name + ".csv");
    } catch (const InputError& e) {
      throw InputError("workpiece '" + spec.name + "': " + e.what());
    }
  }
}

// ---- Writing ----

std::string csv_name(const WorkpieceSpec& spec) { return spec.name + ".csv"; }

// What every manifest says of its [[workpiece]] tables.
constexpr std::string_view kWorkpieceTablesComment =
    "# Each [[workpiece]] names its profile, a CSV file beside this one, and the\n"
    "# settings it holds for itself in place of a job's.\n";

std::string manifest_header(std::size_t count, std::uint64_t seed) {
  return fmt::format(
      "# deburr workpiece set: {0} workpieces drawn with seed {1} (docs/MODEL.md,\n"
      "# \"Workpieces and the generator\").\n{2}"
      "# 'deburr workpieces --seed {1} --count {0} --config <this file>', with the\n"
      "# [settings] below given as --set, draws the same set again.\n",
      count, seed, kWorkpieceTablesComment);
}

std::string manifest_entry(const WorkpieceSpec& spec) {
  std::string out = "\n[[workpiece]]\nname = \"" + spec.name + "\"\n";
  if (!spec.family.empty()) out += "family = \"" + spec.family + "\"\n";
  out += "profile = \"" + csv_name(spec) + "\"\n";
  if (spec.settings.empty()) return out;
  std::string settings;
  for (const SettingValue& s : spec.settings) {
    settings += (settings.empty() ? "" : ", ") + s.name + " = " + format_number(s.value);
  }
  return out + "settings = { " + settings + " }\n";
}

std::string manifest_text(std::span<const WorkpieceSpec> specs, const SetProvenance& provenance) {
  std::string out = manifest_header(specs.size(), provenance.seed);
  out += fmt::format("seed = {}\ncount = {}\n\n", provenance.seed, specs.size());
  out += "[settings]\n# The line and the tool the burrs were placed for.\n";
  for (std::string_view name : placement_setting_names()) {
    const SettingField& field = *find_setting(name);
    out += std::string(name) + " = " + setting_text(provenance.settings, field) + "\n";
  }
  out += "\n" + generator_toml(provenance.config);
  for (const WorkpieceSpec& spec : specs) out += manifest_entry(spec);
  return out;
}

// The manifest of a set not drawn from a seed: where it comes from, then its
// workpieces.
std::string manifest_text(std::span<const WorkpieceSpec> specs, std::string_view origin) {
  std::string out = fmt::format("# deburr workpiece set: {} workpiece{}, {}.\n{}", specs.size(),
                                specs.size() == 1 ? "" : "s", origin, kWorkpieceTablesComment);
  for (const WorkpieceSpec& spec : specs) out += manifest_entry(spec);
  return out;
}

// A file of the set, written under a temporary name and then renamed.
struct PendingFile {
  std::filesystem::path temporary;
  std::filesystem::path final;
  std::string text;
};

// Throws unless the set may be written into `dir`.
void check_destination(const std::filesystem::path& dir, std::span<const PendingFile> files,
                       Overwrite overwrite) {
  std::error_code error;
  if (std::filesystem::exists(dir, error) && !std::filesystem::is_directory(dir, error)) {
    throw InputError("'" + dir.string() + "' is not a folder: name a folder for the set");
  }
  if (overwrite == Overwrite::replace) return;
  // The manifest, written last, first: it says a set is there.
  for (auto file = files.rbegin(); file != files.rend(); ++file) {
    if (std::filesystem::exists(file->final, error)) {
      throw InputError("'" + file->final.string() +
                       "' exists already: choose another folder, or replace the set (--force)");
    }
  }
}

// Makes `dir` and any missing parents; the topmost folder it made, if any,
// for removing again should writing fail.
std::optional<std::filesystem::path> make_folder(const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::path topmost;
  for (std::filesystem::path p = std::filesystem::absolute(dir).lexically_normal();
       !p.empty() && !std::filesystem::exists(p, error); p = p.parent_path()) {
    topmost = p;
    if (p == p.parent_path()) break;
  }
  if (topmost.empty()) return std::nullopt;
  std::filesystem::create_directories(dir, error);
  if (error) {
    throw InputError("cannot make folder '" + dir.string() + "': " + error.message());
  }
  return topmost;
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) {
    throw InputError("cannot write '" + path.string() +
                     "': check the folder's permissions and free space");
  }
}

void move_into_place(const PendingFile& file) {
  std::error_code error;
  std::filesystem::rename(file.temporary, file.final, error);
  if (error) {
    throw InputError("cannot write '" + file.final.string() + "': " + error.message());
  }
}

// Writes the checked set `specs` and the text of its manifest, `manifest`,
// into `dir` (write_workpiece_set()).
void write_set_files(const std::filesystem::path& dir, std::span<const WorkpieceSpec> specs,
                     const std::string& manifest, Overwrite overwrite) {
  std::vector<PendingFile> files;
  for (const WorkpieceSpec& spec : specs) {
    files.push_back(
        {dir / ("." + csv_name(spec) + ".tmp"), dir / csv_name(spec), spec.profile_csv});
  }
  const std::string manifest_name(kManifestName);
  files.push_back({dir / ("." + manifest_name + ".tmp"), dir / manifest_name, manifest});
  check_destination(dir, files, overwrite);
  const std::optional<std::filesystem::path> made = make_folder(dir);
  std::size_t attempted = 0;  // files whose temporary was (or was being) written
  try {
    for (; attempted < files.size(); ++attempted) {
      write_text(files[attempted].temporary, files[attempted].text);
    }
    for (const PendingFile& file : files) move_into_place(file);
  } catch (const InputError&) {
    std::error_code ignored;
    for (std::size_t i = 0; i <= attempted && i < files.size(); ++i) {
      if (std::filesystem::is_regular_file(files[i].temporary, ignored)) {
        std::filesystem::remove(files[i].temporary, ignored);
      }
    }
    if (made) std::filesystem::remove_all(*made, ignored);
    throw;
  }
}

// ---- Reading ----

// Throws unless `node` is a whole number in [least, most].
void check_whole(const toml::node& node, const std::string& what, std::int64_t least,
                 std::int64_t most, const std::string& source) {
  const std::optional<std::int64_t> value =
      node.is_integer() ? node.value<std::int64_t>() : std::nullopt;
  if (!value || *value < least || *value > most) {
    throw InputError(fmt::format("{}: {} must be a whole number from {} to {}",
                                 source_line(source, node), what, least, most));
  }
}

// The line and tool of a generated set, checked as settings.
void check_placement(const toml::node& node, const std::string& source) {
  const toml::table* table = node.as_table();
  if (table == nullptr) {
    throw InputError(source_line(source, node) + ": settings must be a table");
  }
  const auto names = placement_setting_names();
  Settings scratch;
  for (auto&& [key, value] : *table) {
    const std::string name(key.str());
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      throw InputError(source_line(source, value) + ": setting '" + name +
                       "' in a manifest's [settings]: it holds the line and tool the burrs were "
                       "placed for, L, w and x2_init");
    }
    const std::optional<double> number = finite_toml_number(value);
    if (!number) {
      throw InputError(source_line(source, value) + ": settings." + name +
                       " must be a finite number");
    }
    at_node(source, value, [&] { apply_setting(scratch, name, format_number(*number)); });
  }
}

// The manifest's keys beside its workpieces: each checked, none returned.
void check_provenance(const toml::table& root, const std::string& source) {
  for (auto&& [key, node] : root) {
    const std::string name(key.str());
    if (name == "seed") {
      check_whole(node, "seed", 0, static_cast<std::int64_t>(kMaxSeed), source);
    } else if (name == "count") {
      check_whole(node, "count", 1, kMaxWorkpieces, source);
    } else if (name == "settings") {
      check_placement(node, source);
    } else if (name == "generator") {
      const toml::table* table = node.as_table();
      if (table == nullptr) {
        throw InputError(source_line(source, node) + ": generator must be a table");
      }
      generator_config_from_toml(*table, source);
    } else if (name != "workpiece") {
      throw InputError(source_line(source, node) + ": unknown key '" + name +
                       "' in a workpiece manifest; the keys are seed, count, [settings], "
                       "[generator] and [[workpiece]]");
    }
  }
}

std::vector<SettingValue> read_settings(const toml::node& node, const std::string& source) {
  const toml::table* table = node.as_table();
  if (table == nullptr) {
    throw InputError(source_line(source, node) +
                     ": a workpiece's settings must be a table, e.g. settings = { Ke1 = 8000 }");
  }
  std::vector<std::pair<std::size_t, SettingValue>> settings;  // by their table order
  for (auto&& [key, value] : *table) {
    const std::string name(key.str());
    const SettingField& field =
        at_node(source, value, [&]() -> const SettingField& { return per_workpiece_field(name); });
    const std::optional<double> number = finite_toml_number(value);
    if (!number) {
      throw InputError(source_line(source, value) + ": setting " + name +
                       " must be a finite number");
    }
    const SettingValue setting{name, *number};
    at_node(source, value, [&] { check_setting(setting); });
    settings.emplace_back(order_of(field), setting);
  }
  std::sort(settings.begin(), settings.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<SettingValue> ordered;
  for (auto& [order, setting] : settings) ordered.push_back(std::move(setting));
  return ordered;
}

// The text of the profile `node` names, relative to `folder`.
std::string read_profile(const toml::node& node, const std::filesystem::path& folder,
                         const std::string& source) {
  const std::filesystem::path path = folder / read_string(node, "profile", source);
  const std::string text = at_node(source, node, [&] { return read_text_file(path, "profile"); });
  check_profile(text, path.string());
  return text;
}

// Reads one [[workpiece]]; `lines` holds the names read so far and their lines.
WorkpieceSpec read_workpiece(const toml::node& node, const std::filesystem::path& folder,
                             const std::string& source, std::map<std::string, int>& lines) {
  const toml::table* table = node.as_table();
  if (table == nullptr) {
    throw InputError(source_line(source, node) +
                     ": each workpiece must be a [[workpiece]] table with a name and a profile");
  }
  WorkpieceSpec spec;
  const toml::node* profile = nullptr;
  for (auto&& [key, value] : *table) {
    const std::string name(key.str());
    if (name == "name") {
      spec.name = read_string(value, "name", source);
      at_node(source, value, [&] { check_name(spec.name); });
      const int line = static_cast<int>(value.source().begin.line);
      if (const auto [seen, added] = lines.emplace(spec.name, line); !added) {
        throw InputError(
            fmt::format("{}: workpiece name '{}' is given twice (also at line {}): "
                        "names must be unique",
                        source_line(source, value), spec.name, seen->second));
      }
    } else if (name == "family") {
      spec.family = read_string(value, "family", source);
      at_node(source, value, [&] { check_family(spec.family); });
    } else if (name == "profile") {
      profile = &value;
    } else if (name == "settings") {
      spec.settings = read_settings(value, source);
    } else {
      throw InputError(source_line(source, value) + ": unknown key '" + name +
                       "' in a [[workpiece]]; the keys are name, family, profile and settings");
    }
  }
  if (spec.name.empty()) {
    throw InputError(source_line(source, node) +
                     ": a [[workpiece]] has no name: give it one, e.g. name = \"left-edge\"");
  }
  if (profile == nullptr) {
    throw InputError(source_line(source, node) + ": workpiece '" + spec.name +
                     "' has no profile: name its CSV file, e.g. profile = \"" + spec.name +
                     ".csv\"");
  }
  spec.profile_csv = read_profile(*profile, folder, source);
  return spec;
}

}  // namespace

bool names_workpiece_set(std::string_view case_name) {
  return std::filesystem::path(case_name).extension() == ".toml";
}

std::vector<CaseSpec> workpiece_set_cases(const std::string& case_name,
                                          const std::filesystem::path& base_dir) {
  const std::filesystem::path given(case_name);
  const std::filesystem::path manifest = given.is_absolute() ? given : base_dir / given;
  std::vector<CaseSpec> cases;
  for (WorkpieceSpec& spec : read_workpiece_manifest(manifest)) {
    const std::string name = (given.parent_path() / spec.name).string();
    cases.push_back({name, std::move(spec.profile_csv), std::move(spec.settings), name});
  }
  return cases;
}

void write_workpiece_set(const std::filesystem::path& dir, std::span<const WorkpieceSpec> specs,
                         const SetProvenance& provenance, Overwrite overwrite) {
  check_set(specs);
  write_set_files(dir, specs, manifest_text(specs, provenance), overwrite);
}

void write_workpiece_set(const std::filesystem::path& dir, std::span<const WorkpieceSpec> specs,
                         std::string_view origin, Overwrite overwrite) {
  check_set(specs);
  write_set_files(dir, specs, manifest_text(specs, origin), overwrite);
}

std::vector<WorkpieceSpec> workpieces_of_cases(std::span<const CaseSpec> cases) {
  std::vector<std::string> built_in;
  for (const CaseSpec& spec : cases) {
    if (spec.profile_csv.empty()) built_in.push_back(case_label(spec));
  }
  if (!built_in.empty()) {
    throw InputError(fmt::format(
        "the set holds the built-in case{} {}: a workpiece set holds profiles only, so name {} "
        "in the job beside the set",
        built_in.size() == 1 ? "" : "s", fmt::join(built_in, ", "),
        built_in.size() == 1 ? "it" : "them"));
  }
  std::set<std::string> taken;
  std::vector<WorkpieceSpec> specs;
  for (const CaseSpec& spec : cases) {
    const std::string base = name_of_case(spec.name);
    std::string name = base;
    for (int n = 2; !taken.insert(name).second; ++n) name = base + "-" + std::to_string(n);
    specs.push_back({name, "", spec.profile_csv, spec.settings});
  }
  return specs;
}

std::vector<WorkpieceSpec> read_workpiece_manifest(const std::filesystem::path& path) {
  return parse_workpiece_manifest(read_text_file(path, "workpiece manifest"), path.string(),
                                  path.parent_path());
}

std::vector<WorkpieceSpec> parse_workpiece_manifest(std::string_view text,
                                                    const std::string& source,
                                                    const std::filesystem::path& folder) {
  const toml::table root = parse_toml_text(text, source);
  check_provenance(root, source);
  const toml::node_view<const toml::node> list = root["workpiece"];
  if (!list) {
    throw InputError(source +
                     ": lists no workpiece: give each one a [[workpiece]] table with a name and "
                     "a profile");
  }
  const toml::array* workpieces = list.as_array();
  if (workpieces == nullptr || workpieces->empty()) {
    throw InputError(source_line(source, *list.node()) +
                     ": workpiece must be [[workpiece]] tables, each with a name and a profile");
  }
  if (workpieces->size() > static_cast<std::size_t>(kMaxWorkpieces)) {
    throw InputError(fmt::format("{}: a set holds at most {} workpieces, not {}", source,
                                 kMaxWorkpieces, workpieces->size()));
  }
  std::map<std::string, int> lines;
  std::vector<WorkpieceSpec> specs;
  for (const toml::node& node : *workpieces) {
    specs.push_back(read_workpiece(node, folder, source, lines));
  }
  return specs;
}

}  // namespace deburr
