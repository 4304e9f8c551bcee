// Workpieces and sets of them. A workpiece is a burr profile together with
// the process settings that differ on it (Ke1, C_fri, x1_init, ...). A set
// is kept as plain files in one folder: a manifest, workpieces.toml, naming
// each workpiece, its family, its profile CSV (a file beside the manifest)
// and its settings, and for a generated set the seed, count and generator
// configuration it was drawn with (docs/MODEL.md, "Workpieces and the
// generator").
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/settings.hpp"
#include "optimizer/case_spec.hpp"

namespace deburr {

struct WorkpieceSpec {
  std::string name;         // unique within a set, e.g. "w0003-spike"
  std::string family;       // "spike", ... (workpiece_generator.hpp) or "" for a hand-written one
  std::string profile_csv;  // the profile's CSV text, as core/burr_case.hpp parses it
  // Settings this workpiece holds for itself, in place of a job's: only
  // per_workpiece_fields() (core/settings.hpp), in the settings table's order.
  std::vector<SettingValue> settings;

  bool operator==(const WorkpieceSpec&) const = default;
};

// The manifest's file name in a set's folder.
inline constexpr std::string_view kManifestName = "workpieces.toml";

// The most workpieces a set holds.
inline constexpr int kMaxWorkpieces = 10000;

struct GeneratorConfig;  // optimizer/workpiece_generator.hpp

// How a generated set was drawn, written into its manifest so that the set
// can be drawn again from it.
struct SetProvenance {
  std::uint64_t seed;
  const GeneratorConfig& config;
  const Settings&
      settings;  // the base settings; the manifest keeps the line and tool (L, w, x2_init)
};

// Whether writing a set may replace a set already in its folder.
enum class Overwrite { refuse, replace };

// Writes `specs` into folder `dir` (made if missing, with its parents):
// DIR/<name>.csv for each workpiece and the manifest DIR/workpieces.toml.
// Everything is checked before anything is written, and the files are
// written under temporary names and renamed into place, the manifest last,
// so that a refusal or a failure leaves no file made or changed. Throws
// InputError for an empty set, an invalid or repeated name, an unknown
// family, a setting that is unknown, cannot differ per workpiece or is out of
// its range, a profile that does not parse, `dir` not being a folder, a
// manifest or profile file already there (unless `overwrite` is replace),
// and a file that cannot be written.
void write_workpiece_set(const std::filesystem::path& dir, std::span<const WorkpieceSpec> specs,
                         const SetProvenance& provenance, Overwrite overwrite = Overwrite::refuse);

// The same for a set that was not drawn from a seed, such as a stored run's:
// its manifest names no seed, count, [settings] or [generator], and its
// first comment line says where the set comes from, "deburr workpiece set:
// <N> workpieces, <origin>".
void write_workpiece_set(const std::filesystem::path& dir, std::span<const WorkpieceSpec> specs,
                         std::string_view origin, Overwrite overwrite = Overwrite::refuse);

// `cases` as workpieces of a set, each with its profile's text and its own
// settings, so that the set's manifest, named by a job, gives back the same
// surfaces and settings. A workpiece is named after its case's name: the
// folders of its path and its file name without ".csv", joined by '-'
// ("seed11/e1/w0003-spike" is "seed11-e1-w0003-spike", "../profiles/step.csv"
// "profiles-step"), any character a name may not hold made '_', and "-2",
// "-3", ... added to a name given already (a profile listed twice with other
// settings). Throws InputError for a built-in case: a set holds profiles, and
// a built-in case is named as itself (case1) beside the set.
std::vector<WorkpieceSpec> workpieces_of_cases(std::span<const CaseSpec> cases);

// The workpieces of the manifest at `path`, each with its profile's text
// read from its CSV file (a path relative to the manifest's folder). A
// hand-written manifest needs only [[workpiece]] tables with a name and a
// profile; seed, count, [settings] and [generator] are checked when given.
// Throws a one-line InputError naming the file and line for a missing or
// unreadable manifest or profile, TOML that does not parse, an unknown key,
// an unknown setting, a setting that cannot differ per workpiece or is out of
// its range, an invalid or repeated name, an unknown family (of a workpiece
// or in [generator]), a profile that does not parse, and an empty manifest.
std::vector<WorkpieceSpec> read_workpiece_manifest(const std::filesystem::path& path);

// Whether a job's case names a workpiece set (its manifest, a .toml file)
// rather than a built-in case or a profile.
bool names_workpiece_set(std::string_view case_name);

// The cases of the set whose manifest a job names as `case_name` (relative
// to `base_dir`): each workpiece as a profile with its own settings, named
// and listed as the manifest's folder as given, then its name
// ("train/w0003-spike"). Throws InputError as read_workpiece_manifest().
std::vector<CaseSpec> workpiece_set_cases(const std::string& case_name,
                                          const std::filesystem::path& base_dir);

// The same from a manifest's text already read (`source` names it in
// errors), its profile paths relative to `folder`.
std::vector<WorkpieceSpec> parse_workpiece_manifest(std::string_view text,
                                                    const std::string& source,
                                                    const std::filesystem::path& folder);

}  // namespace deburr
