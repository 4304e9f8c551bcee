#include "rule_engine.hpp"

#include <fl/Headers.h>
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "core/input_error.hpp"
#include "core/numbers.hpp"
#include "core/rule_base.hpp"

namespace deburr {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::array<RuleInput, 3> kInputs = {RuleInput::e1, RuleInput::v2, RuleInput::e2};

// The range fuzzylite samples an input over when it is given no inputs: wide
// enough to hold every ramp. Values outside it are used as they are.
struct InputRange {
  double min, max;
};
InputRange engine_range(RuleInput input) {
  switch (input) {
    case RuleInput::e1:
      return {-2, 6};
    case RuleInput::v2:
      return {-10, 40};
    case RuleInput::e2:
      return {0, 40};
  }
  return {0, 0};
}

std::string input_description(RuleInput input) {
  const char* meaning = input == RuleInput::e1 ? "e1 = xd1 - x1, commanded minus actual normal "
                                                 "position, in mm"
                        : input == RuleInput::v2
                            ? "v2 = dx2/dt, the velocity along the line, in mm/s"
                            : "e2 = xd2 - x2, commanded minus actual position "
                              "along the line, in mm";
  return std::string(meaning) + "; term T_rK is region K of rule table T";
}

// A value of an engine input in engine units, to 15 significant digits: the
// conversion's last-bit noise would make 0.075 read 0.07500000000000001.
double engine_value(double si) {
  if (std::isinf(si)) return si;
  return std::stod(fmt::format("{:.15g}", si * kEngineUnitsPerSi));
}

// Trapezoid and Constant whose parameters are written with the shortest text
// that reads back as the same number (fuzzylite writes a fixed number of
// decimals), so an exported file is exact and still readable.
class ExactTrapezoid : public fl::Trapezoid {
 public:
  using Trapezoid::Trapezoid;
  std::string parameters() const override {
    return fmt::format("{} {} {} {}", exact_text(getVertexA()), exact_text(getVertexB()),
                       exact_text(getVertexC()), exact_text(getVertexD()));
  }
  ExactTrapezoid* clone() const override { return new ExactTrapezoid(*this); }

 private:
  static std::string exact_text(double x) {
    return std::isinf(x) ? (x < 0 ? "-inf" : "inf") : format_number(x);
  }
};

class ExactConstant : public fl::Constant {
 public:
  using Constant::Constant;
  std::string parameters() const override { return format_number(getValue()); }
  ExactConstant* clone() const override { return new ExactConstant(*this); }
};

// The trapezoid of one region: the ramps of the boundaries below and above
// it, in engine units; open ends at ±inf.
struct Shape {
  double a = -kInf, b = -kInf, c = kInf, d = kInf;
};

Shape region_shape(const RuleBase& rules, int table, int region) {
  Shape s;
  if (region > 0) {
    const RuleBase::Ramp& below = rules.ramp(table, region - 1);
    s.a = engine_value(below.lo);
    s.b = engine_value(below.lo + below.span);
  }
  if (region + 1 < rule_tables()[table].regions) {
    const RuleBase::Ramp& above = rules.ramp(table, region);
    s.c = engine_value(above.lo);
    s.d = engine_value(above.lo + above.span);
  }
  return s;
}

std::string shape_text(const Shape& s) {
  auto text = [](double x) { return std::isinf(x) ? (x < 0 ? "-inf" : "inf") : format_number(x); };
  return fmt::format("{} {} {} {}", text(s.a), text(s.b), text(s.c), text(s.d));
}

std::string names_text(const std::set<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return text.empty() ? "none" : text;
}

[[noreturn]] void differs(const std::string& source, const std::string& what) {
  throw InputError(fmt::format("{} is not a deburr rule base: {}", source, what));
}

template <typename Variable>
std::set<std::string> variable_names(const std::vector<Variable*>& variables) {
  std::set<std::string> names;
  for (const Variable* v : variables) names.insert(v->getName());
  return names;
}

void check_variable_names(const std::set<std::string>& got, const std::set<std::string>& want,
                          const std::string& kind, const std::string& source) {
  if (got != want) {
    differs(source, fmt::format("its {} variables are {}, not {}", kind, names_text(got),
                                names_text(want)));
  }
}

// The terms of `variable` by name, each of type T; `want` names them all.
template <typename T>
std::map<std::string, const T*> terms_of(const fl::Variable& variable,
                                         const std::set<std::string>& want,
                                         const std::string& source) {
  std::map<std::string, const T*> terms;
  std::set<std::string> names;
  for (std::size_t i = 0; i < variable.numberOfTerms(); ++i) {
    const fl::Term* term = variable.getTerm(i);
    names.insert(term->getName());
    const T* typed = dynamic_cast<const T*>(term);
    if (!typed) {
      differs(source, fmt::format("term {} of {} is a {}, not a {}", term->getName(),
                                  variable.getName(), term->className(), T().className()));
    }
    terms[term->getName()] = typed;
  }
  if (names != want) {
    differs(source, fmt::format("the terms of {} are {}, not {}", variable.getName(),
                                names_text(names), names_text(want)));
  }
  if (!variable.isEnabled() || variable.isLockValueInRange()) {
    differs(source, fmt::format("{} must be enabled with lock-range false", variable.getName()));
  }
  return terms;
}

std::set<std::string> region_term_names(RuleInput input) {
  std::set<std::string> names;
  for (int t = 0; t < kTableCount; ++t) {
    if (rule_tables()[t].input != input) continue;
    for (int r = 0; r < rule_tables()[t].regions; ++r) names.insert(region_term_name(t, r));
  }
  return names;
}

// The softness whose ramps the terms have: the first table's first ramp
// against its ramp at softness 1, to 12 digits (the file's numbers carry the
// conversion to engine units).
double softness_of(const fl::Trapezoid& first_region) {
  Settings widest;
  widest.softness = 1;
  const RuleBase::Ramp full = RuleBase(widest).ramp(0, 0);
  const double span = first_region.getVertexD() - first_region.getVertexC();
  return std::stod(fmt::format("{:.12g}", span / (full.span * kEngineUnitsPerSi)));
}

// The first term of `variable` whose vertices are not those `softness`
// gives (to 1e-9 engine units), said as such; nothing if all fit.
std::optional<std::string> shape_mismatch(const std::map<std::string, const fl::Trapezoid*>& terms,
                                          const std::string& variable, double softness) {
  Settings settings;
  settings.softness = softness;
  const RuleBase rules(settings);
  auto close = [](double x, double y) {
    return x == y || std::abs(x - y) <= 1e-9 * std::max(1.0, std::abs(y));
  };
  for (int t = 0; t < kTableCount; ++t) {
    if (enum_name(rule_tables()[t].input) != variable) continue;
    for (int r = 0; r < rule_tables()[t].regions; ++r) {
      const fl::Trapezoid& term = *terms.at(region_term_name(t, r));
      const Shape want = region_shape(rules, t, r);
      const Shape got{term.getVertexA(), term.getVertexB(), term.getVertexC(), term.getVertexD()};
      if (!close(got.a, want.a) || !close(got.b, want.b) || !close(got.c, want.c) ||
          !close(got.d, want.d) || term.getHeight() != 1) {
        return fmt::format(
            "term {} of {} is Trapezoid {}{}, where softness {} puts it at {} (the regions are "
            "fixed; only consequents are learned)",
            term.getName(), variable, shape_text(got),
            term.getHeight() != 1 ? " with a height" : "", format_number(softness),
            shape_text(want));
      }
    }
  }
  return std::nullopt;
}

using InputTerms = std::map<std::string, std::map<std::string, const fl::Trapezoid*>>;

std::optional<std::string> shapes_mismatch(const InputTerms& terms, double softness) {
  for (const auto& [variable, trapezoids] : terms) {
    if (auto problem = shape_mismatch(trapezoids, variable, softness)) return problem;
  }
  return std::nullopt;
}

// The number that follows `label` in `text` (up to a blank, ';' or ','), if any.
std::optional<double> number_after(std::string_view text, std::string_view label) {
  const std::size_t at = text.find(label);
  if (at == std::string::npos) return std::nullopt;
  const std::size_t start = at + label.size();
  const std::size_t end = text.find_first_of(" ;,", start);
  return parse_finite(text.substr(start, end - start));
}

std::string engine_description(double softness) {
  return fmt::format(
      "deburr rule base, zero-order Takagi-Sugeno, softness {}; inputs in mm and mm/s; outputs "
      "in table units, each times its scale the SI change of its parameter per control instant",
      format_number(softness));
}

std::string output_description(const RuleTableLayout& table, double scale) {
  return fmt::format(
      "change of {} per control instant in table units of {} {}; term pK is the consequent of "
      "region K",
      table.name, format_number(scale), table.si_unit);
}

// The statement line of a rule base of `softness` and `scales` (see
// statement_line()).
std::string statement_text(double softness, const std::array<double, kTableCount>& scales) {
  std::string units;
  for (int t = 0; t < kTableCount; ++t) {
    const RuleTableLayout& table = rule_tables()[t];
    units += fmt::format("{}{} {} {}", t > 0 ? ", " : "", table.name, format_number(scales[t]),
                         table.si_unit);
  }
  return fmt::format("deburr rule base: softness {}; table units of {}", format_number(softness),
                     units);
}

// The number `text` states after `label`, if `text` is exactly what
// `describe` writes of it.
template <typename Describe>
std::optional<double> stated_number(std::string_view text, std::string_view label,
                                    const Describe& describe) {
  const std::optional<double> number = number_after(text, label);
  if (!number || describe(*number) != text) return std::nullopt;
  return number;
}

// The (table, region) a rule maps, or -1 and the reason it is not one of
// make_rule_engine()'s.
struct RuleMapping {
  int table = -1, region = -1;
};

RuleMapping mapping_of(const fl::Rule& rule, const std::string& source) {
  if (!rule.isLoaded()) {
    differs(source,
            fmt::format("its rule '{}' names a variable or term it does not have", rule.getText()));
  }
  const fl::Expression* antecedent = rule.getAntecedent()->getExpression();
  const auto* if_part = dynamic_cast<const fl::Proposition*>(antecedent);
  const std::vector<fl::Proposition*>& then_parts = rule.getConsequent()->conclusions();
  if (!if_part || !if_part->hedges.empty() || then_parts.size() != 1 ||
      !then_parts[0]->hedges.empty() || rule.getWeight() != 1 || !rule.isEnabled()) {
    differs(source, fmt::format("its rule '{}' is not of the form 'if INPUT is T_rK then T is pK'",
                                rule.getText()));
  }
  const fl::Proposition& then_part = *then_parts[0];
  for (int t = 0; t < kTableCount; ++t) {
    const RuleTableLayout& table = rule_tables()[t];
    if (then_part.variable->getName() != table.name) continue;
    for (int r = 0; r < table.regions; ++r) {
      if (then_part.term->getName() != consequent_term_name(r)) continue;
      if (if_part->variable->getName() != enum_name(table.input) ||
          if_part->term->getName() != region_term_name(t, r)) {
        differs(source, fmt::format("its rule '{}' should read 'if {} is {} then {} is {}'",
                                    rule.getText(), enum_name(table.input), region_term_name(t, r),
                                    table.name, consequent_term_name(r)));
      }
      return {t, r};
    }
  }
  return {};  // unreachable: the terms were checked
}

void check_rules(const fl::Engine& engine, const std::string& source) {
  std::set<std::pair<int, int>> seen;
  for (const fl::RuleBlock* block : engine.ruleBlocks()) {
    if (!block->isEnabled() || !block->getActivation() ||
        block->getActivation()->className() != fl::General().className()) {
      differs(source, fmt::format("its rule block '{}' must be enabled with activation General",
                                  block->getName()));
    }
    for (const fl::Rule* rule : block->rules()) {
      RuleMapping m = mapping_of(*rule, source);
      if (!seen.insert({m.table, m.region}).second) {
        differs(source, fmt::format("it has the rule '{}' twice", rule->getText()));
      }
    }
  }
  for (int t = 0; t < kTableCount; ++t) {
    for (int r = 0; r < rule_tables()[t].regions; ++r) {
      if (!seen.count({t, r})) {
        differs(source, fmt::format("it has no rule 'if {} is {} then {} is {}'",
                                    enum_name(rule_tables()[t].input), region_term_name(t, r),
                                    rule_tables()[t].name, consequent_term_name(r)));
      }
    }
  }
}

}  // namespace

std::string region_term_name(int table, int region) {
  return fmt::format("{}_r{}", rule_tables()[table].name, region + 1);
}

std::string consequent_term_name(int region) { return fmt::format("p{}", region + 1); }

std::unique_ptr<fl::Engine> make_rule_engine(const Genes& genes, const Settings& settings,
                                             const std::string& name) {
  const RuleBase rules(settings);
  auto engine = std::make_unique<fl::Engine>(name);
  engine->setDescription(engine_description(settings.softness));
  for (RuleInput input : kInputs) {
    const InputRange range = engine_range(input);
    auto* variable = new fl::InputVariable(std::string(enum_name(input)), range.min, range.max);
    engine->addInputVariable(variable);
    variable->setDescription(input_description(input));
    variable->setLockValueInRange(false);
    for (int t = 0; t < kTableCount; ++t) {
      if (rule_tables()[t].input != input) continue;
      for (int r = 0; r < rule_tables()[t].regions; ++r) {
        const Shape s = region_shape(rules, t, r);
        variable->addTerm(new ExactTrapezoid(region_term_name(t, r), s.a, s.b, s.c, s.d));
      }
    }
  }
  for (int t = 0; t < kTableCount; ++t) {
    const RuleTableLayout& table = rule_tables()[t];
    auto* output =
        new fl::OutputVariable(std::string(table.name), settings.gene_min, settings.gene_max);
    engine->addOutputVariable(output);
    output->setDescription(output_description(table, settings.scales()[t]));
    output->setAggregation(new fl::UnboundedSum);
    output->setDefuzzifier(new fl::WeightedAverage(fl::WeightedAverage::TakagiSugeno));
    output->setDefaultValue(fl::nan);
    output->setLockPreviousValue(false);
    output->setLockValueInRange(false);
    for (int r = 0; r < table.regions; ++r) {
      output->addTerm(new ExactConstant(consequent_term_name(r), genes[table.first_gene + r]));
    }
  }
  auto* block = new fl::RuleBlock("rules");
  engine->addRuleBlock(block);
  block->setDescription("one rule per region of each table, in chromosome order");
  // A rule has one antecedent and weighted-average defuzzification reads the
  // activation degrees alone, so the norms change nothing: these are
  // MATLAB's defaults for a Sugeno system, which its FIS reader expects.
  block->setConjunction(new fl::AlgebraicProduct);
  block->setDisjunction(new fl::AlgebraicSum);
  block->setImplication(new fl::AlgebraicProduct);
  block->setActivation(new fl::General);
  for (int t = 0; t < kTableCount; ++t) {
    const RuleTableLayout& table = rule_tables()[t];
    for (int r = 0; r < table.regions; ++r) {
      block->addRule(
          fl::Rule::parse(fmt::format("if {} is {} then {} is {}", enum_name(table.input),
                                      region_term_name(t, r), table.name, consequent_term_name(r)),
                          engine.get()));
    }
  }
  return engine;
}

std::string statement_line(const Settings& settings) {
  return statement_text(settings.softness, settings.scales());
}

std::optional<RuleStatements> parse_statement_line(std::string_view line) {
  const std::optional<double> softness = number_after(line, "softness ");
  std::array<double, kTableCount> scales{};
  for (int t = 0; t < kTableCount; ++t) {
    const std::optional<double> scale =
        number_after(line, std::string(rule_tables()[t].name) + " ");
    if (!scale) return std::nullopt;
    scales[t] = *scale;
  }
  if (!softness || statement_text(*softness, scales) != line) return std::nullopt;
  RuleStatements stated{softness, {}};
  std::copy(scales.begin(), scales.end(), stated.scales.begin());
  return stated;
}

RuleStatements statements_of_descriptions(const fl::Engine& engine) {
  RuleStatements stated;
  stated.softness = stated_number(engine.getDescription(), "softness ", engine_description);
  for (int t = 0; t < kTableCount; ++t) {
    const RuleTableLayout& table = rule_tables()[t];
    const fl::OutputVariable* output = engine.getOutputVariable(std::string(table.name));
    if (!output) continue;
    stated.scales[t] =
        stated_number(output->getDescription(), "table units of ",
                      [&table](double scale) { return output_description(table, scale); });
  }
  return stated;
}

EngineRules rules_of_engine(const fl::Engine& engine, const std::string& source,
                            std::optional<double> softness,
                            const std::optional<RuleStatements>& stated) {
  std::set<std::string> inputs, tables;
  for (RuleInput input : kInputs) inputs.insert(std::string(enum_name(input)));
  for (const RuleTableLayout& table : rule_tables()) tables.insert(std::string(table.name));
  check_variable_names(variable_names(engine.inputVariables()), inputs, "input", source);
  check_variable_names(variable_names(engine.outputVariables()), tables, "output", source);

  EngineRules found;
  for (int t = 0; t < kTableCount; ++t) {
    const RuleTableLayout& table = rule_tables()[t];
    const fl::OutputVariable& output = *engine.getOutputVariable(std::string(table.name));
    std::set<std::string> want;
    for (int r = 0; r < table.regions; ++r) want.insert(consequent_term_name(r));
    auto constants = terms_of<fl::Constant>(output, want, source);
    const auto* defuzzifier = dynamic_cast<const fl::WeightedAverage*>(output.getDefuzzifier());
    if (!defuzzifier || defuzzifier->getType() == fl::WeightedAverage::Tsukamoto) {
      differs(source, fmt::format("output {} must be defuzzified by WeightedAverage "
                                  "(TakagiSugeno)",
                                  table.name));
    }
    for (int r = 0; r < table.regions; ++r) {
      const double value = constants.at(consequent_term_name(r))->getValue();
      if (!std::isfinite(value)) {
        differs(source, fmt::format("term {} of {} is {}, not a finite number",
                                    consequent_term_name(r), table.name, value));
      }
      found.genes[table.first_gene + r] = value;
    }
  }
  const RuleStatements statements = stated.value_or(statements_of_descriptions(engine));
  found.scales = statements.scales;

  InputTerms trapezoids;
  for (RuleInput input : kInputs) {
    const std::string name(enum_name(input));
    trapezoids[name] =
        terms_of<fl::Trapezoid>(*engine.getInputVariable(name), region_term_names(input), source);
  }
  const double inferred = softness_of(*trapezoids.at("e1").at(region_term_name(0, 0)));
  if (statements.softness && std::abs(*statements.softness - inferred) > 1e-9) {
    throw InputError(fmt::format(
        "{} contradicts itself: it states softness {}, but its ramps are those of softness {}: "
        "correct the statement, or write the rules again with 'deburr rules'",
        source, format_number(*statements.softness), format_number(inferred)));
  }
  const double from_file = statements.softness.value_or(inferred);
  found.softness = softness.value_or(from_file);
  if (!(found.softness >= 0 && found.softness <= 1)) {
    differs(source, fmt::format("the ramps of its terms are those of softness {}, outside [0, 1]",
                                found.softness));
  }
  if (std::optional<std::string> problem = shapes_mismatch(trapezoids, found.softness)) {
    if (softness && !shapes_mismatch(trapezoids, from_file)) {
      throw InputError(
          fmt::format("{} has the ramps of softness {}, not of softness {}: drop "
                      "--set softness, or write the rules again with it",
                      source, format_number(from_file), format_number(*softness)));
    }
    differs(source, *problem);
  }
  check_rules(engine, source);
  return found;
}

}  // namespace deburr
