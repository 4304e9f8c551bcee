// The workpiece generator: families of burr profiles (ramps, steps, spikes,
// gaps, sawtooths, rough burrs, several burrs on one edge) with a spread of
// the process settings, drawn from a seed. Workpiece i of seed S is drawn from
// a stream of its own (Rng::for_workpiece(S, i)), so it is the same whatever
// the count and on any number of threads. docs/MODEL.md ("Workpieces and the
// generator") gives each family's shape and distributions.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/enum_names.hpp"
#include "core/settings.hpp"
#include "optimizer/workpiece_set.hpp"

namespace deburr {

enum class Family { ramp, step, spike, gap, sawtooth, rough, multi };

inline constexpr std::size_t kFamilyCount = 7;

constexpr std::array<EnumName<Family>, kFamilyCount> enum_names(Family) {
  return {{{Family::ramp, "ramp"},
           {Family::step, "step"},
           {Family::spike, "spike"},
           {Family::gap, "gap"},
           {Family::sawtooth, "sawtooth"},
           {Family::rough, "rough"},
           {Family::multi, "multi"}}};
}

// The interval [min, max] a value is drawn from, uniformly.
struct Range {
  double min;
  double max;

  bool operator==(const Range&) const = default;
};

// The range one per-workpiece setting is drawn from.
struct SettingSpread {
  const SettingField* field;  // one of per_workpiece_fields()
  Range range;

  bool operator==(const SettingSpread&) const = default;
};

// Every per-workpiece setting with its default range, in the settings
// table's order: Ke1, Ke2 [5e3, 1.5e4], C_fri [0.2, 0.4], kb [3.5e-4, 6.5e-4],
// sigma [5e-4, 1.5e-3], x1_init [0.398, 0.3995]; the others (Be1, Be2) are not
// spread: their range is their default alone.
std::vector<SettingSpread> default_spread();

// What the generator draws. Lengths are in metres along the line x2.
struct GeneratorConfig {
  // How often each family is drawn, by Family; a weight of 0 is never drawn.
  std::array<double, kFamilyCount> weights{1, 1, 1, 1, 1, 1, 1};
  Range height{1e-4, 3e-3};           // the peak height of each burr
  Range span{2e-3, 4.5e-2};           // a burr's length, at most the room it has
  Range position{0, 1};               // where a burr starts in its room: 0 first, 1 last
  Range burrs{2, 4};                  // burrs of a multi workpiece (whole numbers)
  Range spike_width{2e-4, 2e-3};      // a spike's width at its base
  Range sawtooth_period{1e-3, 8e-3};  // a sawtooth's tooth length
  Range roughness{0.2, 0.8};          // a rough burr's deepest dip, as a share of its peak
  Range gap{1e-3, 1e-2};              // a gap's burr-free stretch, at most half its burr
  std::vector<SettingSpread> spread = default_spread();  // the process spread

  // Throws InputError naming the first key whose range is out of bounds, or
  // for weights that are all 0.
  void validate() const;

  bool operator==(const GeneratorConfig&) const = default;
};

// A point of a burr profile: x2 along the line, h the burr height [m].
struct BurrPoint {
  double x2;
  double h;
};

// The CSV text of `points`: a header line "x2,h", then one "x2,h" line each,
// every number in its shortest text that reads back as the same double.
std::string profile_csv_text(std::span<const BurrPoint> points);

// Workpiece `index` of the set drawn with `seed`: its settings, its family,
// then its shape, from Rng::for_workpiece(seed, index). Burrs lie on the
// line [0, L] of `settings`, starting no earlier than x2_init + w + 1 mm, so
// that none starts under the tool. Throws InputError for an invalid config or
// settings, and for settings that leave no room for a burr.
WorkpieceSpec generate_workpiece(const GeneratorConfig& config, std::uint64_t seed,
                                 std::uint64_t index, const Settings& settings);

// Workpieces 0 .. count-1 of the set drawn with `seed`. A pure function:
// workpiece i is generate_workpiece(config, seed, i, settings) whatever
// `count` is. Throws InputError as generate_workpiece, and for a count outside
// 1 .. kMaxWorkpieces.
std::vector<WorkpieceSpec> generate_workpieces(const GeneratorConfig& config, std::uint64_t seed,
                                               int count, const Settings& settings);

// The settings whose values the generator reads, and a manifest keeps: the
// line and the tool the burrs are placed for.
std::span<const std::string_view> placement_setting_names();

// The [generator] table of a TOML text (a --config file, a manifest, a job
// file), every key checked; the file's other keys and tables are not read.
// Throws one-line InputErrors naming `source` and the line.
GeneratorConfig parse_generator_config(std::string_view text, const std::string& source);

// The same, read from the file at `path`.
GeneratorConfig load_generator_config(const std::filesystem::path& path);

// `config` as a [generator] table, one commented line a key, that
// parse_generator_config reads back as the same config.
std::string generator_toml(const GeneratorConfig& config = {});

}  // namespace deburr
