#include "optimizer/workpiece_generator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "core/burr_case.hpp"
#include "core/input_error.hpp"
#include "core/model.hpp"
#include "core/numbers.hpp"
#include "core/rule_layout.hpp"
#include "core/simulator.hpp"
#include "optimizer/random.hpp"
#include "support/error_message.hpp"

namespace deburr {
namespace {

// The points of a profile's CSV text (after its header line).
std::vector<BurrPoint> points_of(const std::string& csv) {
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "x2,h");
  std::vector<BurrPoint> points;
  while (std::getline(lines, line)) {
    const std::vector<std::string_view> fields = split_list(line);
    EXPECT_EQ(fields.size(), 2u) << line;
    points.push_back({parse_finite(fields.at(0)).value(), parse_finite(fields.at(1)).value()});
  }
  return points;
}

double peak_of(const std::vector<BurrPoint>& points) {
  double peak = 0;
  for (const BurrPoint& p : points) peak = std::max(peak, p.h);
  return peak;
}

std::vector<WorkpieceSpec> default_set(std::uint64_t seed, int count) {
  return generate_workpieces(GeneratorConfig{}, seed, count, Settings{});
}

TEST(WorkpieceGenerator, TheSameSeedGivesTheSameSetAndAnotherSeedAnother) {
  const std::vector<WorkpieceSpec> first = default_set(5, 64);
  EXPECT_EQ(default_set(5, 64), first);
  const std::vector<WorkpieceSpec> other = default_set(6, 64);
  int same = 0;
  for (std::size_t i = 0; i < first.size(); ++i) same += first[i] == other[i] ? 1 : 0;
  EXPECT_EQ(same, 0);
}

TEST(WorkpieceGenerator, WorkpieceIIsTheSameWhateverTheCount) {
  const std::vector<WorkpieceSpec> many = default_set(3, 200);
  for (int count : {1, 5, 64}) {
    const std::vector<WorkpieceSpec> few = default_set(3, count);
    ASSERT_EQ(few.size(), static_cast<std::size_t>(count));
    EXPECT_TRUE(std::equal(few.begin(), few.end(), many.begin())) << count;
  }
  EXPECT_EQ(generate_workpiece(GeneratorConfig{}, 3, 137, Settings{}), many[137]);
}

// The generator holds no state: workpieces drawn on four threads at once,
// each taking every fourth, are those drawn on one.
TEST(WorkpieceGenerator, WorkpiecesDrawnOnSeveralThreadsAreTheSame) {
  const std::vector<WorkpieceSpec> one_thread = default_set(8, 64);
  std::vector<WorkpieceSpec> drawn(one_thread.size());
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < 4; ++t) {
    threads.emplace_back([&drawn, t] {
      for (std::size_t i = t; i < drawn.size(); i += 4) {
        drawn[i] = generate_workpiece(GeneratorConfig{}, 8, i, Settings{});
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(drawn, one_thread);
}

TEST(WorkpieceGenerator, WorkpieceStreamsAreNotTheGenerationsStreams) {
  for (std::uint64_t n : {0u, 1u, 99u}) {
    Rng workpiece = Rng::for_workpiece(1, n);
    Rng generation = Rng::for_generation(1, n);
    EXPECT_NE(workpiece.next(), generation.next()) << n;
  }
}

TEST(WorkpieceGenerator, ASetOf64HoldsEveryFamily) {
  std::set<std::string> families;
  for (const WorkpieceSpec& spec : default_set(1, 64)) families.insert(spec.family);
  const std::vector<std::string_view> all = enum_name_list<Family>();
  EXPECT_EQ(families, std::set<std::string>(all.begin(), all.end()));
}

TEST(WorkpieceGenerator, NamesAreTheIndexAndTheFamily) {
  const std::vector<WorkpieceSpec> specs = default_set(1, 12);
  EXPECT_EQ(specs[3].name, "w0003-" + specs[3].family);
  EXPECT_EQ(specs[11].name, "w0011-" + specs[11].family);
}

// Every height within [0, 3 mm], every burr's peak at least 0.1 mm, every
// point on the line from w + 1 mm past the tool's start to L, x2 in order.
TEST(WorkpieceGenerator, HeightsAndPositionsKeepToTheirRanges) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    for (const WorkpieceSpec& spec : default_set(seed, 64)) {
      const std::vector<BurrPoint> points = points_of(spec.profile_csv);
      ASSERT_GE(points.size(), 3u) << spec.name;
      EXPECT_GE(peak_of(points), 1e-4) << spec.name;
      for (std::size_t i = 0; i < points.size(); ++i) {
        EXPECT_GE(points[i].h, 0) << spec.name;
        EXPECT_LE(points[i].h, 3e-3) << spec.name;
        EXPECT_GE(points[i].x2, Settings{}.w + 1e-3) << spec.name;
        EXPECT_LE(points[i].x2, Settings{}.L) << spec.name;
        if (i > 0) {
          EXPECT_GE(points[i].x2, points[i - 1].x2) << spec.name;
        }
      }
    }
  }
}

TEST(WorkpieceGenerator, EverySettingIsDrawnWithinItsRange) {
  const GeneratorConfig config;
  const std::vector<const SettingField*> fields = per_workpiece_fields();
  for (const WorkpieceSpec& spec : default_set(4, 64)) {
    ASSERT_EQ(spec.settings.size(), fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const SettingValue& s = spec.settings[i];
      EXPECT_EQ(s.name, fields[i]->name);
      EXPECT_GE(s.value, config.spread[i].range.min) << s.name;
      EXPECT_LE(s.value, config.spread[i].range.max) << s.name;
    }
  }
}

TEST(WorkpieceGenerator, TheDefaultSpreadIsTheDocumentedOne) {
  std::map<std::string, Range> spread;
  for (const SettingSpread& s : GeneratorConfig{}.spread)
    spread[std::string(s.field->name)] = s.range;
  const std::map<std::string, Range> documented = {
      {"Be1", {0.5, 0.5}},       {"Be2", {0.5, 0.5}},         {"Ke1", {5e3, 1.5e4}},
      {"Ke2", {5e3, 1.5e4}},     {"C_fri", {0.2, 0.4}},       {"kb", {3.5e-4, 6.5e-4}},
      {"sigma", {5e-4, 1.5e-3}}, {"x1_init", {0.398, 0.3995}}};
  EXPECT_EQ(spread, documented);
}

// Each profile reads as a case under the base settings, and a pass under
// the workpiece's own settings runs to a result.
TEST(WorkpieceGenerator, EveryProfileParsesAndEvaluatesUnderItsSettings) {
  const Settings base;
  const Genes genes = table1_chromosomes().front();
  Workspace workspace;
  for (const WorkpieceSpec& spec : default_set(2, 64)) {
    const Settings settings = with_own_settings(base, spec.settings);
    EXPECT_NO_THROW(parse_profile_case(spec.profile_csv, spec.name, base)) << spec.name;
    const Case c = parse_profile_case(spec.profile_csv, spec.name, settings);
    const EvaluationResult result = evaluate(Model(settings), genes, c, workspace);
    EXPECT_TRUE(std::isfinite(result.score)) << spec.name;
  }
}

// One shape per family, as docs/MODEL.md describes it.
TEST(WorkpieceGenerator, EachFamilyHasItsShape) {
  std::set<std::string> checked;
  for (const WorkpieceSpec& spec : default_set(9, 64)) {
    const std::vector<BurrPoint> p = points_of(spec.profile_csv);
    const double peak = peak_of(p);
    checked.insert(spec.family);
    if (spec.family == "step") {
      ASSERT_EQ(p.size(), 4u);
      EXPECT_EQ(p[1].x2, p[0].x2);
      EXPECT_EQ(p[1].h, p[2].h);
      EXPECT_EQ(p[3].x2, p[2].x2);
    } else if (spec.family == "ramp") {
      ASSERT_EQ(p.size(), 3u);
      EXPECT_TRUE(p[0].x2 == p[1].x2 || p[1].x2 == p[2].x2) << "one edge is sharp";
    } else if (spec.family == "spike") {
      ASSERT_EQ(p.size(), 3u);
      EXPECT_LE(p[2].x2 - p[0].x2, 2e-3 * (1 + 1e-12));
      EXPECT_EQ(p[1].h, peak);
    } else if (spec.family == "gap") {
      ASSERT_EQ(p.size(), 8u);
      EXPECT_EQ(p[3].h, 0);
      EXPECT_EQ(p[4].h, 0);
      EXPECT_GT(p[4].x2, p[3].x2) << "a burr-free stretch inside the burr";
      EXPECT_GT(p[3].x2, p[0].x2);
      EXPECT_LT(p[4].x2, p[7].x2);
    } else if (spec.family == "sawtooth") {
      ASSERT_EQ(p.size() % 2, 1u);
      for (std::size_t i = 1; i < p.size(); i += 2) {
        EXPECT_EQ(p[i].h, peak);
        EXPECT_EQ(p[i + 1].x2, p[i].x2) << "each tooth drops sharply";
        EXPECT_EQ(p[i + 1].h, 0);
      }
    } else if (spec.family == "rough") {
      ASSERT_GE(p.size(), 3u);
      EXPECT_EQ(p.front().h, 0);
      EXPECT_EQ(p.back().h, 0);
      for (std::size_t i = 1; i + 1 < p.size(); ++i) EXPECT_GE(p[i].h, (1 - 0.8) * peak);
    } else if (spec.family == "multi") {
      ASSERT_EQ(p.size() % 4, 0u);
      EXPECT_GE(p.size() / 4, 2u);
      EXPECT_LE(p.size() / 4, 4u);
    }
  }
  EXPECT_EQ(checked.size(), kFamilyCount);
}

TEST(WorkpieceGenerator, AFamilyOfWeightZeroIsNeverDrawn) {
  GeneratorConfig config;
  config.weights.fill(0);
  config.weights[enum_index(Family::spike)] = 3;
  config.weights[enum_index(Family::gap)] = 1;
  std::map<std::string, int> drawn;
  for (const WorkpieceSpec& spec : generate_workpieces(config, 1, 200, Settings{})) {
    ++drawn[spec.family];
  }
  EXPECT_EQ(drawn.size(), 2u);
  EXPECT_GT(drawn["spike"], drawn["gap"]);
  EXPECT_GT(drawn["gap"], 0);
}

TEST(WorkpieceGenerator, BurrsKeepClearOfTheToolsStartOnAnyLine) {
  Settings settings;
  settings.L = 0.2;
  settings.x2_init = 0.03;
  settings.w = 2e-3;
  for (const WorkpieceSpec& spec : generate_workpieces(GeneratorConfig{}, 1, 64, settings)) {
    for (const BurrPoint& p : points_of(spec.profile_csv)) {
      EXPECT_GE(p.x2, 0.03 + 2e-3 + 1e-3) << spec.name;
      EXPECT_LE(p.x2, 0.2) << spec.name;
    }
  }
}

TEST(WorkpieceGenerator, ProfileTextReadsBackBitForBit) {
  const std::vector<BurrPoint> points = {{0.1 + 0.2, 1.0 / 3 * 1e-3},
                                         {std::nextafter(0.4, 1.0), 2.2250738585072014e-308},
                                         {0.049999999999999996, 0.0029999999999999996}};
  const std::vector<BurrPoint> read = points_of(profile_csv_text(points));
  ASSERT_EQ(read.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(read[i].x2), std::bit_cast<std::uint64_t>(points[i].x2));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(read[i].h), std::bit_cast<std::uint64_t>(points[i].h));
  }
}

TEST(WorkpieceGenerator, ItsTomlReadsBackAsTheSameConfig) {
  EXPECT_EQ(parse_generator_config(generator_toml(), "default.toml"), GeneratorConfig{});
  GeneratorConfig config;
  config.weights = {0, 2.5, 1, 0, 0, 7, 1};
  config.height = {0.1 + 0.2 - 0.2999, 1.0 / 3 * 1e-2};
  config.burrs = {3, 3};
  config.spread[2].range = {1234.5678901234567, 98765.43210987654};
  EXPECT_EQ(parse_generator_config(generator_toml(config), "changed.toml"), config);
}

TEST(WorkpieceGenerator, KeysLeftOutKeepTheirDefaults) {
  const GeneratorConfig config =
      parse_generator_config("[generator]\nheight = [0.001, 0.002]\n", "some.toml");
  GeneratorConfig expected;
  expected.height = {0.001, 0.002};
  EXPECT_EQ(config, expected);
}

TEST(WorkpieceGenerator, GivenWeightsReplaceTheDefaultOnes) {
  const GeneratorConfig config =
      parse_generator_config("[generator]\nweights = { spike = 2 }\n", "some.toml");
  std::array<double, kFamilyCount> expected{};
  expected[enum_index(Family::spike)] = 2;
  EXPECT_EQ(config.weights, expected);
}

struct BadGenerator {
  std::string toml;
  std::string mention;
};

TEST(WorkpieceGenerator, BadGeneratorKeysAreOneLineErrorsNamingTheLine) {
  const std::vector<BadGenerator> cases = {
      {"[generator]\nheight = [0.001, 0.002]\nheigth = [0.001, 0.002]\n",
       "gen.toml:3: unknown generator key 'heigth'; the keys are weights, height, span, "
       "position, burrs, spike_width, sawtooth_period, roughness, gap, Be1, Be2, Ke1, Ke2, "
       "C_fri, kb, sigma, x1_init"},
      {"[generator]\nheight = [0.003, 0.001]\n",
       "gen.toml:2: generator.height = [0.003, 0.001] needs 0 < a <= b <= 0.05"},
      {"[generator]\nheight = [0, 0.001]\n", "needs 0 < a <= b <= 0.05"},
      {"[generator]\nheight = [0.001, 0.06]\n", "needs 0 < a <= b <= 0.05"},
      {"[generator]\nheight = 0.001\n",
       "gen.toml:2: generator.height must be two finite numbers [low, high], e.g. height = "
       "[1e-04, 0.003]"},
      {"[generator]\nheight = [0.001, nan]\n", "must be two finite numbers"},
      {"[generator]\nspan = [0.001, 0.002, 0.003]\n", "must be two finite numbers"},
      {"[generator]\nburrs = [2, 3.5]\n",
       "gen.toml:2: generator.burrs = [2, 3.5] needs whole numbers 1 <= a <= b <= 100"},
      {"[generator]\nposition = [0.5, 1.5]\n", "generator.position = [0.5, 1.5] needs 0 <= a"},
      {"[generator]\nsawtooth_period = [0, 0.001]\n", "needs 1e-04 <= a <= b <= 10"},
      {"[generator]\nroughness = [-0.1, 0.5]\n", "needs 0 <= a <= b <= 1"},
      {"[generator]\nweights = { spike = 1, blob = 2 }\n",
       "gen.toml:2: unknown family 'blob' in generator.weights; the families are \"ramp\", "
       "\"step\", \"spike\", \"gap\", \"sawtooth\", \"rough\" or \"multi\""},
      {"[generator]\nweights = { spike = 0 }\n",
       "gen.toml:2: generator.weights gives every family weight 0"},
      {"[generator]\nweights = { spike = -1 }\n",
       "generator.weights.spike = -1 needs 0 <= weight <= 1e+06"},
      {"[generator]\nweights = { spike = \"often\" }\n",
       "generator.weights.spike must be a finite number"},
      {"[generator]\nweights = 3\n", "generator.weights must be a table"},
      {"[generator]\nKe1 = [0, 1e4]\n", "gen.toml:2: generator.Ke1 = [0, 10000] needs 0 < a"},
      {"[generator]\nx1_init = [0.3, 0.4]\n",
       "generator.x1_init = [0.3, 0.4] needs 0.35 <= a <= b <= 0.45"},
      {"[generator]\ndt = [1e-4, 1e-4]\n",
       "gen.toml:2: setting 'dt' cannot differ per workpiece; the ones that can are Be1, Be2, "
       "Ke1, Ke2, C_fri, kb, sigma and x1_init"},
      {"height = [0.001, 0.002]\n", "gen.toml: holds no [generator] table"},
      {"generator = 3\n", "gen.toml:1: generator must be a table"},
      {"[generator]\nheight = [0.001,\n", "gen.toml:2:"},
  };
  for (const BadGenerator& c : cases) {
    const std::string error =
        test::message_of<InputError>([&] { parse_generator_config(c.toml, "gen.toml"); });
    EXPECT_NE(error.find(c.mention), std::string::npos) << c.toml << "\n" << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
}

TEST(WorkpieceGenerator, BadCountsConfigsAndLinesAreRefused) {
  EXPECT_NE(test::message_of<InputError>([] {
              default_set(1, 0);
            }).find("a set holds 1 to 10000 workpieces, not 0"),
            std::string::npos);
  EXPECT_NE(test::message_of<InputError>([] { default_set(1, 10001); }).find("not 10001"),
            std::string::npos);
  Settings short_line;
  short_line.L = 0.002;
  EXPECT_NE(test::message_of<InputError>([&] {
              generate_workpieces(GeneratorConfig{}, 1, 1, short_line);
            }).find("leave no room for a burr"),
            std::string::npos);
  GeneratorConfig config;
  config.span = {0.01, 0.001};
  EXPECT_NE(test::message_of<InputError>([&] {
              generate_workpiece(config, 1, 0, Settings{});
            }).find("generator.span = [0.01, 0.001] needs"),
            std::string::npos);
}

}  // namespace
}  // namespace deburr
