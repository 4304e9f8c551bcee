// A rule base as a fuzzylite engine, and back. The engine is the rule base of
// SPEC 5 in fuzzylite's terms: one input variable per distinct input (e1, v2,
// e2) holding a trapezoid per region of every table that reads it, one output
// variable per table holding a constant per region (the genes, in table
// units), one rule per region, zero-order Takagi–Sugeno with weighted-average
// defuzzification. Its memberships are the ramps of RuleBase, so
// Engine::process() computes what RuleBase::table_output() does.
//
//   auto engine = make_rule_engine(genes, settings, "deburr_run_3");
//   EngineRules back = rules_of_engine(*engine, "run 3");  // back.genes == genes
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "core/rule_layout.hpp"
#include "core/settings.hpp"

namespace fl {
class Engine;
}

namespace deburr {

// fuzzylite takes numbers closer than 1e-6 for equal (its machine epsilon), so
// the engine's inputs are in millimetres (e1, e2) and millimetres per second
// (v2): in metres that tolerance would blur ramps 5e-5 wide. An input of the
// engine is this many times deburr's SI value.
inline constexpr double kEngineUnitsPerSi = 1000;

// The unit of an engine input: "mm" or "mm/s".
std::string_view engine_input_unit(RuleInput input);

// The name of the term for region `region` (0-based) of table `table` on its
// input variable, e.g. "K1_r3", and of its consequent on the table's output
// variable, e.g. "p3".
std::string region_term_name(int table, int region);
std::string consequent_term_name(int region);

// The engine of `genes` under the softness of `settings` (the scales and the
// gene bounds go into the descriptions and the output ranges), named `name`
// (letters, digits and '_').
std::unique_ptr<fl::Engine> make_rule_engine(const Genes& genes, const Settings& settings,
                                             const std::string& name);

// What an engine says of a rule base: the consequents, the softness of its
// ramps, and each table's scale where its description states it (FLL keeps
// descriptions; FIS and FCL do not).
struct EngineRules {
  Genes genes{};
  double softness = 0;
  std::array<std::optional<double>, kTableCount> scales{};
};

// The rules of an engine shaped as make_rule_engine() makes them (any
// softness in [0, 1]). Its softness is `softness` if given, else the one its
// description states (exactly, as written), else the one its ramps have (to
// 12 digits: the file's vertices carry the conversion to engine units).
// Throws InputError, naming `source` and the first thing that differs: a
// variable, a term, its shape, a rule, the defuzzifier, or ramps that are
// not those of the given softness.
EngineRules rules_of_engine(const fl::Engine& engine, const std::string& source,
                            std::optional<double> softness = std::nullopt);

}  // namespace deburr
