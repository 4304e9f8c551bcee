// Rule bases in the fuzzy-logic ecosystem's files: written by fuzzylite's own
// exporters from the engine of rule_engine.hpp (FLL for fuzzylite, FIS for
// MATLAB's Fuzzy Logic Toolbox, FCL of IEC 61131-7 for PLCs; JSON, which
// fuzzylite 6 does not write, is deburr's walk of the same engine), and read
// back by fuzzylite's importers.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "api/rule_engine.hpp"

namespace deburr {

enum class RuleFormat { fll, fis, fcl, json };

// "fll", "fis", "fcl" or "json"; InputError for anything else.
RuleFormat parse_rule_format(std::string_view name);

// The file text of the engine of `genes` under `settings`, named `name`.
// Every number reads back as the same double. A FIS or FCL, which keep no
// descriptions, states the softness and the scales in a comment line
// after fuzzylite's first (statement_line()), where an FLL's descriptions
// state them.
std::string rule_file_text(const Genes& genes, const Settings& settings, RuleFormat format,
                           const std::string& name);

// The rules of the FLL, FIS or FCL file at `path` (by its extension), with
// `softness` if given (see rules_of_engine). InputError for a file fuzzylite
// cannot read or one that is not a deburr rule base, naming what differs.
EngineRules load_rule_file(const std::string& path, std::optional<double> softness = std::nullopt);

// The same of a file's `text` in `format` (not json), named `source` in
// errors. The scales and the softness are those the file states (an FLL in
// its descriptions, a FIS or FCL in its statement line), none where it
// states none; InputError for a stated softness its ramps do not have and
// for a statement line not in deburr's form.
EngineRules rules_of_file_text(const std::string& text, RuleFormat format,
                               const std::string& source,
                               std::optional<double> softness = std::nullopt);

// deburr's own inference (RuleBase) at the inputs of `inputs`, one row of
// e1, v2, e2 in engine units per line (fuzzylite's FLD input: '#' comments,
// an optional header line), as fuzzylite's tool writes it with -of fld
// -dheader true -dinputs true: a header line, then the inputs and the eight
// outputs of each row, separated by spaces. InputError names `source` and
// the line of a row that is not three numbers.
std::string rule_outputs_fld(const Genes& genes, const Settings& settings, std::string_view inputs,
                             const std::string& source);

}  // namespace deburr
