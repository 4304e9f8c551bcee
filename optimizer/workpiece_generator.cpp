#include "workpiece_generator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "core/burr_case.hpp"
#include "core/input_error.hpp"
#include "core/numbers.hpp"
#include "core/text_file.hpp"
#include "optimizer/random.hpp"
#include "optimizer/toml_text.hpp"

namespace deburr {

namespace {

// A burr starts at least w + 1 mm past x2_init. The tool's footprint reaches
// w/2 ahead of its centre, so the tool starts over bare line, never inside a
// burr taller than its distance from the line, and meets every burr's front
// while moving along.
constexpr double kStartMargin = 1e-3;

// A rough burr has a point every 0.5 mm.
constexpr double kRoughSpacing = 5e-4;

// A burr of a multi workpiece spans at most 4/5 of its slot, so that
// neighbours stand apart.
constexpr double kMultiSlotShare = 0.8;

// The largest weight a family may have.
constexpr double kMaxWeight = 1e6;

constexpr std::string_view kPlacementSettings[] = {"L", "w", "x2_init"};

// What the two ends of a range must satisfy: lowest < (or <=) min <= max <=
// highest, whole numbers when `whole`.
struct Bounds {
  double lowest;
  double highest;
  bool lowest_exclusive;
  bool whole;
};

// One range key of [generator] besides the settings' ranges.
struct RangeKey {
  std::string_view name;
  Range GeneratorConfig::*member;
  Bounds bounds;
  std::string_view help;
};

const RangeKey kRangeKeys[] = {
    {"height",
     &GeneratorConfig::height,
     {0, kInstabilityWindow, true, false},
     "peak height of each burr [m]"},
    {"span",
     &GeneratorConfig::span,
     {0, 10, true, false},
     "length of a burr, at most the room it has [m]"},
    {"position",
     &GeneratorConfig::position,
     {0, 1, false, false},
     "where a burr starts in its room: 0 first, 1 last"},
    {"burrs", &GeneratorConfig::burrs, {1, 100, false, true}, "burrs on a multi workpiece"},
    {"spike_width",
     &GeneratorConfig::spike_width,
     {0, 10, true, false},
     "width of a spike at its base [m]"},
    {"sawtooth_period",
     &GeneratorConfig::sawtooth_period,
     {1e-4, 10, false, false},
     "length of a sawtooth's tooth [m]"},
    {"roughness",
     &GeneratorConfig::roughness,
     {0, 1, false, false},
     "a rough burr's deepest dip, as a share of its peak"},
    {"gap",
     &GeneratorConfig::gap,
     {0, 10, true, false},
     "burr-free stretch of a gap, at most half its burr [m]"},
};

// The default ranges of the spread settings; any other per-workpiece
// setting keeps its default.
struct DefaultSpread {
  std::string_view name;
  Range range;
};

constexpr DefaultSpread kDefaultSpread[] = {
    {"Ke1", {5e3, 1.5e4}},    {"Ke2", {5e3, 1.5e4}},     {"C_fri", {0.2, 0.4}},
    {"kb", {3.5e-4, 6.5e-4}}, {"sigma", {5e-4, 1.5e-3}}, {"x1_init", {0.398, 0.3995}},
};

Bounds bounds_of(const SettingField& field) {
  return {field.min, field.max, field.min_exclusive, field.is_integer()};
}

// "generator.<name> = [a, b] needs 0 < a <= b <= 0.05" unless `range` keeps
// within `bounds`.
void check_range(std::string_view name, Range range, const Bounds& bounds) {
  const bool above_lowest =
      bounds.lowest_exclusive ? range.min > bounds.lowest : range.min >= bounds.lowest;
  const bool whole =
      !bounds.whole || (std::floor(range.min) == range.min && std::floor(range.max) == range.max);
  if (std::isfinite(range.min) && std::isfinite(range.max) && above_lowest &&
      range.min <= range.max && range.max <= bounds.highest && whole) {
    return;
  }
  throw InputError(fmt::format(
      "generator.{} = [{}, {}] needs {}{} {} a <= b <= {}", name, format_number(range.min),
      format_number(range.max), bounds.whole ? "whole numbers " : "", format_number(bounds.lowest),
      bounds.lowest_exclusive ? "<" : "<=", format_number(bounds.highest)));
}

void check_weight(Family family, double weight) {
  if (weight >= 0 && weight <= kMaxWeight) return;
  throw InputError(fmt::format("generator.weights.{} = {} needs 0 <= weight <= {}",
                               enum_name(family), format_number(weight),
                               format_number(kMaxWeight)));
}

void check_some_weight(const std::array<double, kFamilyCount>& weights) {
  if (std::any_of(weights.begin(), weights.end(), [](double w) { return w > 0; })) return;
  throw InputError(
      "generator.weights gives every family weight 0: give at least one a weight above 0");
}

// A stretch of the line [start, end].
struct Stretch {
  double start;
  double end;

  double length() const { return end - start; }
  // The point `share` of the way along, never past the end however it rounds.
  double at(double share) const { return std::min(start + length() * share, end); }
};

double draw(Rng& rng, Range range) { return rng.uniform(range.min, range.max); }

int draw_whole(Rng& rng, Range range) {
  return static_cast<int>(range.min) + rng.below(static_cast<int>(range.max - range.min) + 1);
}

// A family drawn with probability proportional to its weight.
Family draw_family(Rng& rng, const std::array<double, kFamilyCount>& weights) {
  const double target = rng.u01() * std::accumulate(weights.begin(), weights.end(), 0.0);
  double cumulative = 0;
  std::size_t last = 0;  // the last family that can be drawn, should rounding leave target
  for (std::size_t f = 0; f < kFamilyCount; ++f) {
    if (weights[f] <= 0) continue;
    cumulative += weights[f];
    last = f;
    if (target < cumulative) break;
  }
  return enum_names(Family{})[last].value;
}

// A burr's stretch: its length drawn from `length` (at most `most`), its
// start placed within `room` by the position range.
Stretch place(Rng& rng, const GeneratorConfig& config, Range length, Stretch room, double most) {
  const double span = std::min(draw(rng, length), most);
  const double start = room.start + draw(rng, config.position) * (room.length() - span);
  return {start, std::min(start + span, room.end)};
}

using Points = std::vector<BurrPoint>;

// Rising from nothing to the peak with a sharp back, or the mirror image.
Points ramp(Rng& rng, const GeneratorConfig& config, Stretch room) {
  const double h = draw(rng, config.height);
  const Stretch b = place(rng, config, config.span, room, room.length());
  if (rng.below(2) == 0) return {{b.start, 0}, {b.end, h}, {b.end, 0}};
  return {{b.start, 0}, {b.start, h}, {b.end, 0}};
}

// Flat, with sharp edges.
Points step(Rng& rng, const GeneratorConfig& config, Stretch room) {
  const double h = draw(rng, config.height);
  const Stretch b = place(rng, config, config.span, room, room.length());
  return {{b.start, 0}, {b.start, h}, {b.end, h}, {b.end, 0}};
}

// A narrow triangle.
Points spike(Rng& rng, const GeneratorConfig& config, Stretch room) {
  const double h = draw(rng, config.height);
  const Stretch b = place(rng, config, config.spike_width, room, room.length());
  return {{b.start, 0}, {b.at(0.5), h}, {b.end, 0}};
}

// A flat burr with a burr-free stretch inside it, which leaves at least an
// eighth of the burr on either side.
Points gap(Rng& rng, const GeneratorConfig& config, Stretch room) {
  const double h = draw(rng, config.height);
  const Stretch b = place(rng, config, config.span, room, room.length());
  const double length = std::min(draw(rng, config.gap), b.length() / 2);
  const double start = b.start + rng.uniform(0.25, 0.75) * (b.length() - length);
  const double end = std::min(start + length, b.end);
  return {{b.start, 0}, {b.start, h}, {start, h}, {start, 0},
          {end, 0},     {end, h},     {b.end, h}, {b.end, 0}};
}

// Teeth of equal length, each rising from nothing to the peak and dropping
// sharply: as many as fit the burr at the drawn period, rounded, at least one.
Points sawtooth(Rng& rng, const GeneratorConfig& config, Stretch room) {
  const double h = draw(rng, config.height);
  const Stretch b = place(rng, config, config.span, room, room.length());
  const double period = draw(rng, config.sawtooth_period);
  const int teeth = std::max(1, static_cast<int>(std::floor(b.length() / period + 0.5)));
  Points points{{b.start, 0}};
  for (int k = 1; k <= teeth; ++k) {
    const double end = b.at(static_cast<double>(k) / teeth);
    points.push_back({end, h});
    points.push_back({end, 0});
  }
  return points;
}

// A point every 0.5 mm (at least one inside the burr), each at the peak less
// a uniform share of up to `roughness` of it; one point, drawn, is the peak.
Points rough(Rng& rng, const GeneratorConfig& config, Stretch room) {
  const double h = draw(rng, config.height);
  const Stretch b = place(rng, config, config.span, room, room.length());
  const double roughness = draw(rng, config.roughness);
  const int intervals = std::max(2, static_cast<int>(std::floor(b.length() / kRoughSpacing)));
  const int peak = 1 + rng.below(intervals - 1);
  Points points{{b.start, 0}};
  for (int k = 1; k < intervals; ++k) {
    const double dip = roughness * rng.u01();
    points.push_back({b.at(static_cast<double>(k) / intervals), k == peak ? h : h * (1 - dip)});
  }
  points.push_back({b.end, 0});
  return points;
}

// Several burrs, one in each of as many equal slots of the room: each a
// trapezoid (ramps of a quarter of its length) of its own height and length.
Points multi(Rng& rng, const GeneratorConfig& config, Stretch room) {
  const int burrs = draw_whole(rng, config.burrs);
  Points points;
  for (int j = 0; j < burrs; ++j) {
    const Stretch slot{room.at(static_cast<double>(j) / burrs),
                       room.at(static_cast<double>(j + 1) / burrs)};
    const double h = draw(rng, config.height);
    const Stretch b = place(rng, config, config.span, slot, kMultiSlotShare * slot.length());
    points.insert(points.end(), {{b.start, 0}, {b.at(0.25), h}, {b.at(0.75), h}, {b.end, 0}});
  }
  return points;
}

// Each family's shape, in the order of Family.
using Shape = Points (*)(Rng&, const GeneratorConfig&, Stretch);
constexpr Shape kShapes[kFamilyCount] = {ramp, step, spike, gap, sawtooth, rough, multi};

// The stretch of the line burrs may lie on: from w + 1 mm past the tool's
// start (and not before the line's start) to L. Checks the inputs first.
Stretch room_for_burrs(const GeneratorConfig& config, const Settings& settings) {
  config.validate();
  settings.validate();
  const Stretch room{std::max(0.0, settings.x2_init + settings.w + kStartMargin), settings.L};
  if (!(room.length() > 0)) {
    throw InputError(fmt::format(
        "settings L = {}, x2_init = {} and w = {} leave no room for a burr: a burr starts at "
        "least w + 1 mm past x2_init and ends by L",
        format_number(settings.L), format_number(settings.x2_init), format_number(settings.w)));
  }
  return room;
}

WorkpieceSpec draw_workpiece(const GeneratorConfig& config, std::uint64_t seed, std::uint64_t index,
                             Stretch room) {
  Rng rng = Rng::for_workpiece(seed, index);
  WorkpieceSpec spec;
  for (const SettingSpread& spread : config.spread) {
    spec.settings.push_back({std::string(spread.field->name), draw(rng, spread.range)});
  }
  const Family family = draw_family(rng, config.weights);
  spec.family = enum_name(family);
  spec.name = fmt::format("w{:04}-{}", index, spec.family);
  spec.profile_csv = profile_csv_text(kShapes[enum_index(family)](rng, config, room));
  return spec;
}

// The [a, b] a generator key holds.
Range read_range(const toml::node& node, std::string_view name, Range example, const Bounds& bounds,
                 const std::string& source) {
  const std::string at = source_line(source, node);
  const toml::array* list = node.as_array();
  std::optional<double> low, high;
  if (list != nullptr && list->size() == 2) {
    low = finite_toml_number(*list->get(0));
    high = finite_toml_number(*list->get(1));
  }
  if (!low || !high) {
    throw InputError(
        fmt::format("{}: generator.{} must be two finite numbers [low, high], e.g. "
                    "{} = [{}, {}]",
                    at, name, name, format_number(example.min), format_number(example.max)));
  }
  at_node(source, node, [&] { check_range(name, {*low, *high}, bounds); });
  return {*low, *high};
}

std::array<double, kFamilyCount> read_weights(const toml::node& node, const std::string& source) {
  const toml::table* table = node.as_table();
  if (table == nullptr) {
    throw InputError(source_line(source, node) +
                     ": generator.weights must be a table of families and weights, e.g. "
                     "weights = { spike = 2, step = 1 }");
  }
  std::array<double, kFamilyCount> weights{};  // a family left out is never drawn
  for (auto&& [key, value] : *table) {
    const std::string at = source_line(source, value);
    const std::optional<Family> family = parse_enum<Family>(key.str());
    if (!family) {
      throw InputError(
          fmt::format("{}: unknown family '{}' in generator.weights; the families "
                      "are {}",
                      at, key.str(), quoted_alternatives(enum_name_list<Family>())));
    }
    const std::optional<double> weight = finite_toml_number(value);
    if (!weight) {
      throw InputError(at + ": generator.weights." + std::string(key.str()) +
                       " must be a finite number");
    }
    at_node(source, value, [&] { check_weight(*family, *weight); });
    weights[enum_index(*family)] = *weight;
  }
  at_node(source, node, [&] { check_some_weight(weights); });
  return weights;
}

const RangeKey* find_range_key(std::string_view name) {
  for (const RangeKey& key : kRangeKeys) {
    if (key.name == name) return &key;
  }
  return nullptr;
}

// Every key of [generator], as an error lists them.
std::string generator_keys(const GeneratorConfig& config) {
  std::string list = "weights";
  for (const RangeKey& key : kRangeKeys) list += ", " + std::string(key.name);
  for (const SettingSpread& spread : config.spread) list += ", " + std::string(spread.field->name);
  return list;
}

// The setting key `name` of a [generator] table: its spread in `config`.
// Throws for a setting that cannot differ per workpiece.
SettingSpread& spread_of(GeneratorConfig& config, std::string_view name) {
  const SettingField& field = per_workpiece_field(name);
  for (SettingSpread& spread : config.spread) {
    if (spread.field == &field) return spread;
  }
  throw std::logic_error("no spread of per-workpiece setting " + std::string(name));
}

// "<key> = <value>" padded to the comment column, then "# <help>".
std::string commented(const std::string& assignment, std::string_view help) {
  return fmt::format("{:<34}# {}\n", assignment, help);
}

// "[a, b]", as a [generator] table writes a range.
std::string bracketed(Range range) {
  return "[" + format_number(range.min) + ", " + format_number(range.max) + "]";
}

}  // namespace

std::vector<SettingSpread> default_spread() {
  const Settings defaults;
  std::vector<SettingSpread> spread;
  for (const SettingField* field : per_workpiece_fields()) {
    const double value = setting_value(defaults, *field);
    Range range{value, value};
    for (const DefaultSpread& given : kDefaultSpread) {
      if (given.name == field->name) range = given.range;
    }
    spread.push_back({field, range});
  }
  return spread;
}

void GeneratorConfig::validate() const {
  for (std::size_t f = 0; f < kFamilyCount; ++f) {
    check_weight(enum_names(Family{})[f].value, weights[f]);
  }
  check_some_weight(weights);
  for (const RangeKey& key : kRangeKeys) check_range(key.name, this->*key.member, key.bounds);
  for (const SettingSpread& s : spread) check_range(s.field->name, s.range, bounds_of(*s.field));
}

std::string profile_csv_text(std::span<const BurrPoint> points) {
  std::string text = "x2,h\n";
  for (const BurrPoint& point : points) {
    text += format_number(point.x2) + "," + format_number(point.h) + "\n";
  }
  return text;
}

WorkpieceSpec generate_workpiece(const GeneratorConfig& config, std::uint64_t seed,
                                 std::uint64_t index, const Settings& settings) {
  return draw_workpiece(config, seed, index, room_for_burrs(config, settings));
}

std::vector<WorkpieceSpec> generate_workpieces(const GeneratorConfig& config, std::uint64_t seed,
                                               int count, const Settings& settings) {
  if (count < 1 || count > kMaxWorkpieces) {
    throw InputError(fmt::format("a set holds 1 to {} workpieces, not {}", kMaxWorkpieces, count));
  }
  const Stretch room = room_for_burrs(config, settings);
  std::vector<WorkpieceSpec> specs;
  specs.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    specs.push_back(draw_workpiece(config, seed, static_cast<std::uint64_t>(i), room));
  }
  return specs;
}

std::span<const std::string_view> placement_setting_names() { return kPlacementSettings; }

GeneratorConfig generator_config_from_toml(const toml::table& table, const std::string& source) {
  GeneratorConfig config;
  for (auto&& [key, node] : table) {
    const std::string name(key.str());
    if (name == "weights") {
      config.weights = read_weights(node, source);
    } else if (const RangeKey* range_key = find_range_key(name)) {
      config.*range_key->member =
          read_range(node, name, config.*range_key->member, range_key->bounds, source);
    } else if (find_setting(name) != nullptr) {
      SettingSpread& spread =
          at_node(source, node, [&]() -> SettingSpread& { return spread_of(config, name); });
      spread.range = read_range(node, name, spread.range, bounds_of(*spread.field), source);
    } else {
      throw InputError(source_line(source, node) + ": unknown generator key '" + name +
                       "'; the keys are " + generator_keys(config));
    }
  }
  return config;
}

GeneratorConfig parse_generator_config(std::string_view text, const std::string& source) {
  const toml::table root = parse_toml_text(text, source);
  const toml::node_view<const toml::node> node = root["generator"];
  if (!node) {
    throw InputError(source +
                     ": holds no [generator] table: put the generator's keys under [generator] "
                     "('deburr workpieces --print-default-config' writes one)");
  }
  const toml::table* table = node.as_table();
  if (table == nullptr) {
    throw InputError(source_line(source, *node.node()) + ": generator must be a table");
  }
  return generator_config_from_toml(*table, source);
}

GeneratorConfig load_generator_config(const std::filesystem::path& path) {
  return parse_generator_config(read_text_file(path, "generator configuration"), path.string());
}

std::string generator_toml(const GeneratorConfig& config) {
  std::string weights;
  for (std::size_t f = 0; f < kFamilyCount; ++f) {
    weights += fmt::format("{}{} = {}", f == 0 ? "" : ", ", enum_names(Family{})[f].name,
                           format_number(config.weights[f]));
  }
  std::string out =
      "[generator]\n"
      "# The workpiece generator (docs/MODEL.md, \"Workpieces and the generator\").\n"
      "# Every key may be left out for its default. Each workpiece draws its settings,\n"
      "# its family and its shape; a range [a, b] is drawn from uniformly. Lengths are\n"
      "# in metres. How often each family is drawn (a family left out of weights, or of\n"
      "# weight 0, is never drawn):\n";
  out += "weights = { " + weights + " }\n";
  for (const RangeKey& key : kRangeKeys) {
    out += commented(std::string(key.name) + " = " + bracketed(config.*key.member), key.help);
  }
  out += "# The process spread: the settings each workpiece holds for itself.\n";
  for (const SettingSpread& s : config.spread) {
    out += commented(std::string(s.field->name) + " = " + bracketed(s.range), s.field->help);
  }
  return out;
}

}  // namespace deburr
