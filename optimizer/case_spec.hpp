// The cases a job is scored on, as its file names them. A case is a
// workpiece: a built-in burr or a measured profile, with the settings it has
// of its own (the process spread and registration, per_workpiece_fields()),
// which override the job's for its passes alone.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/burr_case.hpp"
#include "core/model.hpp"
#include "core/settings.hpp"

namespace deburr {

// A setting a workpiece has of its own, by its name in Settings.
struct SettingValue {
  std::string name;
  double value;

  bool operator==(const SettingValue&) const = default;
};

// Where the workpiece generator drew a case from: workpiece `index` of the
// set of `seed` (a job's { generate = N, seed = S }), which a resampling job
// draws afresh for each epoch.
struct DrawnFrom {
  std::uint64_t seed;
  std::uint64_t index;

  bool operator==(const DrawnFrom&) const = default;
};

struct CaseSpec {
  std::string name;                         // a built-in case name, or the profile path as given
  std::string profile_csv;                  // the profile's text; empty for a built-in case
  std::vector<SettingValue> settings = {};  // its own settings, in the settings table's order
  std::string label = {};               // how runs list it; empty: its name, then its own settings
  std::optional<DrawnFrom> drawn = {};  // a drawn workpiece's seed and index; none otherwise

  bool operator==(const CaseSpec&) const = default;
};

// A built-in case, or a profile CSV read from `name` (relative to
// `base_dir`). Throws InputError for a name that is neither.
CaseSpec case_spec(const std::string& name, const std::filesystem::path& base_dir);

// The case's name as runs list it: its label, else its name, then its own
// settings, if any, e.g. "case1 (Ke1=5000, C_fri=0.35)".
std::string case_label(const CaseSpec& spec);

// The case_label() of each of `cases`, in order.
std::vector<std::string> case_labels(std::span<const CaseSpec> cases);

// The per-workpiece setting called `name` (core/settings.hpp). Throws
// InputError for an unknown setting and for one that cannot differ per
// workpiece, naming those that can.
const SettingField& per_workpiece_field(std::string_view name);

// `base` with `own` applied, validated. Throws InputError for a setting that
// cannot differ per workpiece or is out of its range, and for settings that
// contradict each other.
Settings with_own_settings(const Settings& base, std::span<const SettingValue> own);

// Sets the case's own setting `name` to `value`, kept in the settings
// table's order. Throws InputError (naming the case) for a setting that is
// unknown, may not vary per workpiece, is given twice or is out of range.
void set_case_setting(CaseSpec& spec, const std::string& name, double value);

// The job's settings with the case's own applied (with_own_settings()).
Settings case_settings(const Settings& job_settings, const CaseSpec& spec);

// The case's surface, made under `settings` (the job's: a workpiece's own
// settings leave the grid alone).
Case make_case(const CaseSpec& spec, const Settings& settings);

// The case as a stored job holds it, and back: {"name", "profile_csv" (a
// profile), "settings": {name: value} (when it has its own), "label" (when
// it has one), "drawn": {"seed", "index"} (when drawn)}.
nlohmann::json case_to_json(const CaseSpec& spec);
CaseSpec case_from_json(const nlohmann::json& entry);

}  // namespace deburr
