// The rule base as a fuzzylite engine: fuzzylite's inference equals deburr's,
// every format reads back to the same genes bit for bit, and a file that is
// not a deburr rule base is refused naming what differs.
#include "api/rule_engine.hpp"

#include <fl/Headers.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "api/rule_files.hpp"
#include "core/input_error.hpp"
#include "core/rule_base.hpp"

namespace deburr {
namespace {

// Genes as training leaves them: any double in the bounds, every bit used.
Genes trained_like_genes(unsigned seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> gene(-100, 100);
  Genes genes;
  for (double& g : genes) g = gene(random);
  return genes;
}

Settings with_softness(double softness) {
  Settings settings;
  settings.softness = softness;
  return settings;
}

std::unique_ptr<fl::Engine> imported(const std::string& text, RuleFormat format) {
  switch (format) {
    case RuleFormat::fll:
      return std::unique_ptr<fl::Engine>(fl::FllImporter().fromString(text));
    case RuleFormat::fis:
      return std::unique_ptr<fl::Engine>(fl::FisImporter().fromString(text));
    case RuleFormat::fcl:
      return std::unique_ptr<fl::Engine>(fl::FclImporter().fromString(text));
    case RuleFormat::json:
      break;
  }
  return nullptr;
}

// Inputs in engine units at the fractions `at` of every ramp of every table
// (0 and 1 its ends, 0.5 its boundary).
std::vector<double> ramp_inputs(const RuleBase& rules, std::initializer_list<double> at) {
  std::vector<double> x;
  for (int t = 0; t < kTableCount; ++t) {
    for (int j = 0; j + 1 < rule_tables()[t].regions; ++j) {
      const RuleBase::Ramp& r = rules.ramp(t, j);
      for (double f : at) x.push_back((r.lo + f * r.span) * kEngineUnitsPerSi);
      x.push_back(r.bound * kEngineUnitsPerSi);
    }
  }
  return x;
}

// Inputs that cross every region and ramp of every table: each ramp's ends,
// quarters and boundary, points just inside and outside it, and a dense
// uniform grid over and beyond every input's bounds. The grid's step (a
// prime count of intervals) keeps it off the ramps' ends: a point a rounding
// error away from one is within fuzzylite's machine epsilon of it (the next
// test).
std::vector<double> dense_inputs(const RuleBase& rules) {
  std::vector<double> x =
      ramp_inputs(rules, {-0.5, -1e-3, 0.0, 1e-3, 0.25, 0.5, 0.75, 1 - 1e-3, 1.0, 1 + 1e-3, 1.5});
  for (int i = 0; i <= 20011; ++i) x.push_back(-12 + i * (52.0 / 20011));
  return x;
}

struct Mismatch {
  double worst = 0;
  int points = 0;
};

// fuzzylite's Engine::process() on `engine` against RuleBase::table_output()
// at every input of `inputs`, skipping those `skip` says.
template <typename Skip>
Mismatch compare_inference(fl::Engine& engine, const Genes& genes, const RuleBase& rules,
                           const std::vector<double>& inputs, Skip skip) {
  Mismatch m;
  for (double x : inputs) {
    for (const char* input : {"e1", "v2", "e2"}) engine.setInputValue(input, x);
    engine.process();
    for (int t = 0; t < kTableCount; ++t) {
      const double u = x / kEngineUnitsPerSi;
      if (skip(t, u)) continue;
      const double ours = rules.table_output(t, genes, u);
      const double theirs = engine.getOutputValue(std::string(rule_tables()[t].name));
      m.worst = std::max(m.worst, std::abs(ours - theirs));
      ++m.points;
    }
  }
  return m;
}

auto never = [](int, double) { return false; };

TEST(RuleEngine, FuzzyliteInfersWhatDeburrDoesOnADenseGridForTable1AndTrainedRules) {
  for (double softness : {0.5, 0.25, 1.0}) {
    const Settings settings = with_softness(softness);
    const RuleBase rules(settings);
    const std::vector<double> inputs = dense_inputs(rules);
    // All of Table 1 at the default softness, one chromosome at the others.
    std::vector<Genes> rule_sets = table1_chromosomes();
    if (softness != 0.5) rule_sets.resize(1);
    rule_sets.push_back(trained_like_genes(1));
    rule_sets.push_back(trained_like_genes(2));
    for (const Genes& genes : rule_sets) {
      // The engine as built, and as a user's fuzzylite loads it from the file.
      auto built = make_rule_engine(genes, settings, "grid");
      auto loaded =
          imported(rule_file_text(genes, settings, RuleFormat::fll, "grid"), RuleFormat::fll);
      for (fl::Engine* engine : {built.get(), loaded.get()}) {
        const Mismatch m = compare_inference(*engine, genes, rules, inputs, never);
        EXPECT_LE(m.worst, 1e-12) << "softness " << softness;
        EXPECT_GT(m.points, 8 * 20000);
      }
    }
  }
}

TEST(RuleEngine, WithinFuzzylitesMachineEpsilonOfARampsEndItRoundsTheMembership) {
  const Settings settings;
  const RuleBase rules(settings);
  const Genes genes = trained_like_genes(7);
  auto engine = make_rule_engine(genes, settings, "ends");
  // A membership below fuzzylite's machine epsilon (1e-6) does not fire its
  // rule, and one within it of 1 counts as 1: a difference of at most 1e-6
  // of the consequents' step, only this close to a ramp's end.
  const std::vector<double> ends = ramp_inputs(rules, {1e-9, 1e-7, 1 - 1e-7, 1 - 1e-9});
  const double step = 200;  // the widest step between two genes in [-100, 100]
  EXPECT_LE(compare_inference(*engine, genes, rules, ends, never).worst, 1e-6 * step);
  const double default_epsilon = fl::fuzzylite::macheps();
  fl::fuzzylite::setMachEps(0);
  EXPECT_LE(compare_inference(*engine, genes, rules, ends, never).worst, 1e-12);
  fl::fuzzylite::setMachEps(default_epsilon);
}

TEST(RuleEngine, CrispRulesAgreeOffTheBoundariesAndFuzzyliteAveragesOnThem) {
  const Settings settings = with_softness(0);
  const RuleBase rules(settings);
  const Genes genes = trained_like_genes(3);
  auto engine = make_rule_engine(genes, settings, "crisp");
  // fuzzylite takes values within 1e-6 (engine units) of a vertex for equal,
  // so at a crisp boundary both regions fire fully and it returns their
  // mean, where deburr's regions include their lower bound (SPEC 5).
  auto near_boundary = [](int t, double u) {
    for (double b : rule_tables()[t].boundaries()) {
      if (std::abs(u - b) * kEngineUnitsPerSi < 1e-6) return true;
    }
    return false;
  };
  const Mismatch off = compare_inference(*engine, genes, rules, dense_inputs(rules), near_boundary);
  EXPECT_LE(off.worst, 1e-12);
  EXPECT_GT(off.points, 8 * 20000);

  const RuleTableLayout& k1 = rule_tables()[4];
  const double boundary = k1.bounds[2];  // between K1's regions 3 and 4
  engine->setInputValue("e1", boundary * kEngineUnitsPerSi);
  engine->process();
  const double* p = genes.data() + k1.first_gene;
  EXPECT_DOUBLE_EQ(engine->getOutputValue("K1"), (p[2] + p[3]) / 2);
  EXPECT_EQ(rules.table_output(4, genes, boundary), p[3]);
}

TEST(RuleEngine, EveryFormatReadsBackToTheSameGenesBitForBitCrispAndSoft) {
  std::vector<Genes> rule_sets = {table1_chromosome(0), table1_chromosome(9),
                                  trained_like_genes(4)};
  Genes extremes = trained_like_genes(5);
  extremes[0] = 1e-300;  // below fuzzylite's rounding to zero at any usual count of digits
  extremes[1] = -0.1;
  extremes[2] = 1e6;
  rule_sets.push_back(extremes);
  for (double softness : {0.0, 0.3, 0.5, 1.0}) {
    const Settings settings = with_softness(softness);
    for (const Genes& genes : rule_sets) {
      for (RuleFormat format : {RuleFormat::fll, RuleFormat::fis, RuleFormat::fcl}) {
        const std::string text = rule_file_text(genes, settings, format, "trip");
        const EngineRules back = rules_of_engine(*imported(text, format), "the file");
        for (int i = 0; i < kGeneCount; ++i) {
          EXPECT_EQ(std::bit_cast<std::uint64_t>(back.genes[i]),
                    std::bit_cast<std::uint64_t>(genes[i]))
              << "gene " << i << " softness " << softness << " format " << static_cast<int>(format);
        }
        EXPECT_EQ(back.softness, softness);
      }
    }
  }
  EXPECT_EQ(fl::fuzzylite::decimals(), 3) << "an export leaves fuzzylite's settings as they were";
}

// Rules trained with other scales than the defaults read back with them:
// an FLL states them in its descriptions, a FIS or FCL in its statement
// line (before, those two stated none, and simulated under the defaults).
TEST(RuleEngine, EveryFormatStatesItsExactSoftnessAndScales) {
  Settings settings = with_softness(0.123456789012345);
  settings.scale_K1 = 60;
  settings.scale_X2d = 7e-5;
  const Genes genes = trained_like_genes(8);
  for (RuleFormat format : {RuleFormat::fll, RuleFormat::fis, RuleFormat::fcl}) {
    const std::string text = rule_file_text(genes, settings, format, "digits");
    const EngineRules back = rules_of_file_text(text, format, "the file");
    EXPECT_EQ(back.softness, settings.softness) << static_cast<int>(format);
    EXPECT_EQ(back.genes, genes);
    for (int t = 0; t < kTableCount; ++t) {
      ASSERT_TRUE(back.scales[t].has_value()) << "table " << t << " " << static_cast<int>(format);
      EXPECT_EQ(*back.scales[t], settings.scales()[t]);
    }
  }
  const std::string fis = rule_file_text(genes, settings, RuleFormat::fis, "digits");
  EXPECT_NE(fis.find("\n#deburr rule base: softness 0.123456789012345; table units of M1 5e-04 "
                     "kg, M2 0.001 kg, B1 1 N s/m, B2 1 N s/m, K1 60 N/m, K2 1 N/m, X1d 1e-05 m, "
                     "X2d 7e-05 m\n"),
            std::string::npos)
      << fis;

  // The engine alone, without the FIS's comment line: the ramps give the softness.
  const EngineRules from_ramps = rules_of_engine(*imported(fis, RuleFormat::fis), "the FIS");
  EXPECT_NEAR(from_ramps.softness, settings.softness, 1e-9);
  EXPECT_FALSE(from_ramps.scales[4].has_value());
  const std::string fll = rule_file_text(genes, settings, RuleFormat::fll, "digits");
  try {
    rules_of_engine(*imported(fll, RuleFormat::fll), "the FLL", 0.3);
    ADD_FAILURE() << "softness 0.3 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "the FLL has the ramps of softness 0.123456789012345, not of softness 0.3: drop "
              "--set softness, or write the rules again with it");
  }
}

// `text` with `from` replaced by `to`.
std::string edited(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

std::string refusal_of(const std::string& text, RuleFormat format) {
  try {
    rules_of_file_text(text, format, "rules file 'x'");
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

// A file whose statements disagree with its ramps is refused in one line,
// whichever format states them; before, an FLL's description was dropped
// without a word for the softness of the ramps.
TEST(RuleEngine, AStatedSoftnessThatIsNotTheRampsIsRefused) {
  const Genes genes = table1_chromosome(0);
  const std::string want =
      "rules file 'x' contradicts itself: it states softness 0.3, but its ramps are those of "
      "softness 0.5: correct the statement, or write the rules again with 'deburr rules'";
  for (RuleFormat format : {RuleFormat::fll, RuleFormat::fis, RuleFormat::fcl}) {
    const std::string text = rule_file_text(genes, Settings{}, format, "t1");
    EXPECT_EQ(refusal_of(edited(text, "softness 0.5;", "softness 0.3;"), format), want)
        << static_cast<int>(format);
  }
}

// Only a description or statement line in the form deburr writes states a
// number: free text that happens to hold "table units of 90" states no scale
// (before, it changed the scale), and a statement line not in deburr's form
// is refused naming it.
TEST(RuleEngine, FreeTextStatesNoScaleAndAnEditedStatementLineIsRefused) {
  Settings settings;
  settings.scale_K1 = 60;
  const Genes genes = table1_chromosome(0);
  const std::string fll = rule_file_text(genes, settings, RuleFormat::fll, "t1");
  const std::string free_text =
      edited(fll, "change of K1 per control instant in table units of 60 N/m",
             "K1 gains, in table units of 90 N/m");
  const EngineRules back = rules_of_file_text(free_text, RuleFormat::fll, "the FLL");
  EXPECT_FALSE(back.scales[4].has_value());
  ASSERT_TRUE(back.scales[5].has_value());
  EXPECT_EQ(*back.scales[5], settings.scale_K2);

  const std::string fis = rule_file_text(genes, settings, RuleFormat::fis, "t1");
  EXPECT_EQ(refusal_of(edited(fis, "K1 60 N/m", "K1 60 N/m (trained)"), RuleFormat::fis),
            "rules file 'x': its line 'deburr rule base: softness 0.5; table units of M1 5e-04 "
            "kg, M2 0.001 kg, B1 1 N s/m, B2 1 N s/m, K1 60 N/m (trained), K2 1 N/m, X1d 1e-05 "
            "m, X2d 5e-05 m' does not state the softness and the scales as 'deburr rules' writes "
            "them: correct it, or delete it (the settings' scales then apply)");
  // Without the line (a FIS another tool wrote), nothing is stated.
  const std::size_t line = fis.find("#deburr");
  std::string without = fis;
  without.erase(line, fis.find('\n', line) + 1 - line);
  EXPECT_FALSE(rules_of_file_text(without, RuleFormat::fis, "the FIS").scales[4].has_value());
}

TEST(RuleEngine, TheFileIsReadableAndNamesItsUnits) {
  const std::string fll = rule_file_text(table1_chromosome(0), Settings{}, RuleFormat::fll, "t1");
  EXPECT_NE(fll.find("term: K1_r3 Trapezoid -0.025 0.025 0.075 0.125\n"), std::string::npos);
  EXPECT_NE(fll.find("term: p1 Constant -2\n"), std::string::npos);
  EXPECT_NE(fll.find("rule: if v2 is K2_r2 then K2 is p2\n"), std::string::npos);
  EXPECT_NE(fll.find("defuzzifier: WeightedAverage TakagiSugeno"), std::string::npos);
  EXPECT_NE(fll.find("in mm/s"), std::string::npos);
  EXPECT_NE(fll.find("table units of 30 N/m"), std::string::npos);
}

TEST(RuleEngine, JsonHoldsTheSameEngine) {
  const Genes genes = trained_like_genes(6);
  const nlohmann::json j =
      nlohmann::json::parse(rule_file_text(genes, Settings{}, RuleFormat::json, "j"));
  ASSERT_EQ(j["inputs"].size(), 3u);
  ASSERT_EQ(j["outputs"].size(), 8u);
  EXPECT_EQ(j["rules"].size(), std::size_t(kGeneCount));
  EXPECT_EQ(j["inputs"][0]["terms"].size(), 22u);                      // M1, B1, K1 and X1d read e1
  EXPECT_TRUE(j["inputs"][0]["terms"][0]["parameters"][0].is_null());  // -inf
  for (int t = 0; t < kTableCount; ++t) {
    const RuleTableLayout& table = rule_tables()[t];
    const nlohmann::json& output = j["outputs"][t];
    EXPECT_EQ(output["name"], table.name);
    for (int r = 0; r < table.regions; ++r) {
      EXPECT_EQ(output["terms"][r]["parameters"][0].get<double>(), genes[table.first_gene + r]);
    }
  }
}

// The FLL of Table 1's first chromosome with `from` replaced by `to`.
std::string edited_fll(const std::string& from, const std::string& to) {
  std::string fll = rule_file_text(table1_chromosome(0), Settings{}, RuleFormat::fll, "edit");
  const std::size_t at = fll.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return fll.replace(at, from.size(), to);
}

std::string refusal(const std::string& fll) {
  try {
    rules_of_engine(*imported(fll, RuleFormat::fll), "rules file 'x.fll'");
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(RuleEngine, AFileThatIsNotADeburrRuleBaseIsRefusedNamingWhatDiffers) {
  EXPECT_EQ(refusal(edited_fll("InputVariable: v2", "InputVariable: speed")),
            "rules file 'x.fll' is not a deburr rule base: its input variables are e1, e2, "
            "speed, not e1, e2, v2");
  EXPECT_EQ(refusal(edited_fll("OutputVariable: K2", "OutputVariable: K3")),
            "rules file 'x.fll' is not a deburr rule base: its output variables are B1, B2, K1, "
            "K3, M1, M2, X1d, X2d, not B1, B2, K1, K2, M1, M2, X1d, X2d");
  EXPECT_EQ(refusal(edited_fll("  term: X2d_r3 Trapezoid 25 35 inf inf\n", "")),
            "rules file 'x.fll' is not a deburr rule base: the terms of e2 are X2d_r1, X2d_r2, "
            "not X2d_r1, X2d_r2, X2d_r3");
  EXPECT_EQ(refusal(edited_fll("K1_r3 Trapezoid -0.025 0.025 0.075 0.125",
                               "K1_r3 Trapezoid -0.025 0.025 0.08 0.125")),
            "rules file 'x.fll' is not a deburr rule base: term K1_r3 of e1 is Trapezoid -0.025 "
            "0.025 0.08 0.125, where softness 0.5 puts it at -0.025 0.025 0.075 0.125 (the "
            "regions are fixed; only consequents are learned)");
  EXPECT_EQ(refusal(edited_fll("M1_r1 Trapezoid", "M1_r1 Triangle -1 0 1 #")),
            "rules file 'x.fll' is not a deburr rule base: term M1_r1 of e1 is a Triangle, not a "
            "Trapezoid");
  EXPECT_EQ(refusal(edited_fll("rule: if e1 is K1_r3 then K1 is p3",
                               "rule: if e1 is K1_r4 then K1 is p3")),
            "rules file 'x.fll' is not a deburr rule base: its rule 'if e1 is K1_r4 then K1 is "
            "p3' should read 'if e1 is K1_r3 then K1 is p3'");
  EXPECT_EQ(refusal(edited_fll("  rule: if e2 is X2d_r2 then X2d is p2\n", "")),
            "rules file 'x.fll' is not a deburr rule base: it has no rule 'if e2 is X2d_r2 then "
            "X2d is p2'");
  EXPECT_EQ(refusal(edited_fll("  defuzzifier: WeightedAverage TakagiSugeno\n  default: nan\n"
                               "  lock-previous: false\n  term: p1 Constant -3",
                               "  defuzzifier: Centroid 100\n  default: nan\n"
                               "  lock-previous: false\n  term: p1 Constant -3")),
            "rules file 'x.fll' is not a deburr rule base: output M2 must be defuzzified by "
            "WeightedAverage (TakagiSugeno)");
  EXPECT_EQ(refusal(edited_fll("term: p1 Constant -2", "term: p1 Constant nan")),
            "rules file 'x.fll' is not a deburr rule base: term p1 of M1 is nan, not a finite "
            "number");
}

}  // namespace
}  // namespace deburr
