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
#include <string_view>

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

// What a rule file states of its rule base beside its terms: the softness
// of its ramps and each table's scale (the SI value of one table unit of its
// consequents). An FLL states them in its descriptions, a FIS or FCL in a
// comment line (rule_files.hpp); a file another tool wrote, or one whose
// statements were edited, may state none of them.
struct RuleStatements {
  std::optional<double> softness;
  std::array<std::optional<double>, kTableCount> scales{};
};

// One line that states the softness and the scales of a rule base under
// `settings`, for the files that keep no descriptions (FIS, FCL: as a
// comment): "deburr rule base: softness 0.5; table units of M1 0.0005 kg, ...".
std::string statement_line(const Settings& settings);

// What a line in the form statement_line() writes states; nothing for a
// line in any other form.
std::optional<RuleStatements> parse_statement_line(std::string_view line);

// What the descriptions of `engine` state: only a description exactly as
// make_rule_engine() writes it states a number, so that free text (edited
// by hand, say) never changes one.
RuleStatements statements_of_descriptions(const fl::Engine& engine);

// What an engine says of a rule base: the consequents, the softness of its
// ramps, and each table's scale where the file states it.
struct EngineRules {
  Genes genes{};
  double softness = 0;
  std::array<std::optional<double>, kTableCount> scales{};
};

// The rules of an engine shaped as make_rule_engine() makes them (any
// softness in [0, 1]), where the file states `stated` (by default, what the
// engine's descriptions state). Its softness is `softness` if given, else
// the one stated (exactly, as written), else the one its ramps have (to 12
// digits: the file's vertices carry the conversion to engine units).
// Throws InputError, naming `source` and the first thing that differs: a
// variable, a term, its shape, a rule, the defuzzifier, ramps that are not
// those of the given softness, or a stated softness that is not the one of
// the ramps.
EngineRules rules_of_engine(const fl::Engine& engine, const std::string& source,
                            std::optional<double> softness = std::nullopt,
                            const std::optional<RuleStatements>& stated = std::nullopt);

}  // namespace deburr
