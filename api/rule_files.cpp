#include "rule_files.hpp"

#include <fl/Headers.h>
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/input_error.hpp"
#include "core/numbers.hpp"
#include "core/rule_base.hpp"
#include "core/text_file.hpp"

namespace deburr {

namespace {

// Every number fuzzylite's exporters write of `engine`: ranges, vertices and
// constants.
std::vector<double> engine_numbers(const fl::Engine& engine) {
  std::vector<double> numbers;
  auto add_variable = [&](const fl::Variable& v) {
    numbers.push_back(v.getMinimum());
    numbers.push_back(v.getMaximum());
    for (std::size_t i = 0; i < v.numberOfTerms(); ++i) {
      for (double x : fl::Op::toScalars(v.getTerm(i)->parameters())) numbers.push_back(x);
    }
  };
  for (const fl::InputVariable* v : engine.inputVariables()) add_variable(*v);
  for (const fl::OutputVariable* v : engine.outputVariables()) add_variable(*v);
  return numbers;
}

// fuzzylite writes numbers with one global count of digits (3 by default,
// which would round the genes). While one of these lives, it writes the
// fewest digits that read every number of an engine back unchanged.
class ExactNumbers {
 public:
  explicit ExactNumbers(const fl::Engine& engine)
      : decimals_(fl::fuzzylite::decimals()), format_(fl::fuzzylite::scalarFormat()) {
    const std::ios_base::fmtflags general{};
    const std::vector<double> numbers = engine_numbers(engine);
    auto exact_at = [&](int digits) {
      for (double x : numbers) {
        if (!std::isfinite(x)) continue;
        if (fl::Op::toScalar(fl::Op::str(x, digits, general)) != x) return false;
      }
      return true;
    };
    int digits = 1;
    while (!exact_at(digits)) ++digits;  // ends by 17 digits for numbers of 1e-17 or more
    fl::fuzzylite::setDecimals(digits);
    fl::fuzzylite::setScalarFormat(general);
  }
  ~ExactNumbers() {
    fl::fuzzylite::setDecimals(decimals_);
    fl::fuzzylite::setScalarFormat(format_);
  }
  ExactNumbers(const ExactNumbers&) = delete;
  ExactNumbers& operator=(const ExactNumbers&) = delete;

 private:
  int decimals_;
  std::ios_base::fmtflags format_;
};

nlohmann::json number_json(double x) {
  return std::isinf(x) ? nlohmann::json() : nlohmann::json(x);
}

nlohmann::json variable_json(const fl::Variable& v) {
  nlohmann::json out = {{"name", v.getName()},
                        {"description", v.getDescription()},
                        {"range", {v.getMinimum(), v.getMaximum()}},
                        {"terms", nlohmann::json::array()}};
  for (std::size_t i = 0; i < v.numberOfTerms(); ++i) {
    const fl::Term* term = v.getTerm(i);
    nlohmann::json parameters = nlohmann::json::array();
    for (double x : fl::Op::toScalars(term->parameters())) parameters.push_back(number_json(x));
    out["terms"].push_back(
        {{"name", term->getName()}, {"type", term->className()}, {"parameters", parameters}});
  }
  return out;
}

// The engine as JSON, in FLL's structure; an open end (±inf) is null.
std::string engine_json(const fl::Engine& engine) {
  nlohmann::json out = {{"engine", engine.getName()},
                        {"description", engine.getDescription()},
                        {"type", "TakagiSugeno"},
                        {"inputs", nlohmann::json::array()},
                        {"outputs", nlohmann::json::array()},
                        {"rules", nlohmann::json::array()}};
  for (const fl::InputVariable* v : engine.inputVariables()) {
    out["inputs"].push_back(variable_json(*v));
  }
  for (const fl::OutputVariable* v : engine.outputVariables()) {
    nlohmann::json output = variable_json(*v);
    output["defuzzifier"] = "WeightedAverage TakagiSugeno";
    out["outputs"].push_back(output);
  }
  for (const fl::RuleBlock* block : engine.ruleBlocks()) {
    for (const fl::Rule* rule : block->rules()) out["rules"].push_back(rule->getText());
  }
  return out.dump(2) + "\n";
}

// The start of the comment line that states a FIS's or FCL's softness and
// scales, which those formats have no descriptions for.
std::string statement_comment(RuleFormat format) { return format == RuleFormat::fis ? "#" : "//"; }

// `text` of a FIS or FCL file with the statement line of `settings` after
// its first line (fuzzylite's own comment, which names its version).
std::string with_statement_line(std::string text, const Settings& settings, RuleFormat format) {
  const std::size_t first_line_end = text.find('\n') + 1;
  return text.insert(first_line_end, statement_comment(format) + statement_line(settings) + "\n");
}

// What the statement line of a FIS or FCL `text` states: nothing where it
// has none (written by another tool); InputError for one that is not in the
// form deburr writes.
RuleStatements statements_of_text(std::string_view text, RuleFormat format,
                                  const std::string& source) {
  const std::string start = statement_comment(format) + "deburr rule base:";
  std::size_t at = text.starts_with(start) ? 0 : text.find("\n" + start);
  if (at == std::string_view::npos) return {};
  if (at > 0) ++at;
  const std::size_t comment = statement_comment(format).size();
  std::string_view line = text.substr(at + comment, text.find('\n', at) - at - comment);
  if (line.ends_with('\r')) line.remove_suffix(1);
  if (std::optional<RuleStatements> stated = parse_statement_line(line)) return *stated;
  throw InputError(fmt::format(
      "{}: its line '{}' does not state the softness and the scales as 'deburr rules' writes "
      "them: correct it, or delete it (the settings' scales then apply)",
      source, line));
}

// The first line of a fuzzylite error: the rest says where in its sources.
std::string fuzzylite_reason(const std::exception& e) {
  std::string what = e.what();
  return what.substr(0, what.find('\n'));
}

}  // namespace

RuleFormat parse_rule_format(std::string_view name) {
  if (name == "fll") return RuleFormat::fll;
  if (name == "fis") return RuleFormat::fis;
  if (name == "fcl") return RuleFormat::fcl;
  if (name == "json") return RuleFormat::json;
  throw InputError(fmt::format("--format takes fll, fis, fcl or json, not '{}'", name));
}

std::string rule_file_text(const Genes& genes, const Settings& settings, RuleFormat format,
                           const std::string& name) {
  const std::unique_ptr<fl::Engine> engine = make_rule_engine(genes, settings, name);
  const ExactNumbers exact(*engine);
  switch (format) {
    case RuleFormat::fll:
      return fl::FllExporter().toString(engine.get()) + "\n";
    case RuleFormat::fis:
      return with_statement_line(fl::FisExporter().toString(engine.get()), settings, format);
    case RuleFormat::fcl:
      return with_statement_line(fl::FclExporter().toString(engine.get()), settings, format);
    case RuleFormat::json:
      return engine_json(*engine);
  }
  return {};
}

EngineRules load_rule_file(const std::string& path, std::optional<double> softness) {
  const std::string extension = std::filesystem::path(path).extension().string();
  const std::optional<RuleFormat> format = extension == ".fll"   ? std::optional(RuleFormat::fll)
                                           : extension == ".fis" ? std::optional(RuleFormat::fis)
                                           : extension == ".fcl" ? std::optional(RuleFormat::fcl)
                                                                 : std::nullopt;
  if (!format) {
    throw InputError(fmt::format(
        "rules file '{}': name an FLL, FIS or FCL file (.fll, .fis, .fcl), as 'deburr rules' "
        "writes them",
        path));
  }
  return rules_of_file_text(read_text_file(path, "rules file"), *format,
                            fmt::format("rules file '{}'", path), softness);
}

EngineRules rules_of_file_text(const std::string& text, RuleFormat format,
                               const std::string& source, std::optional<double> softness) {
  std::unique_ptr<fl::Importer> importer;
  if (format == RuleFormat::fll) importer = std::make_unique<fl::FllImporter>();
  if (format == RuleFormat::fis) importer = std::make_unique<fl::FisImporter>();
  if (format == RuleFormat::fcl) importer = std::make_unique<fl::FclImporter>();
  std::unique_ptr<fl::Engine> engine;
  const bool logging = fl::fuzzylite::isLogging();
  fl::fuzzylite::setLogging(false);  // a rule that does not load is reported below, in one line
  try {
    engine.reset(importer->fromString(text));
  } catch (const std::exception& e) {
    fl::fuzzylite::setLogging(logging);
    throw InputError(fmt::format("{}: fuzzylite cannot read it: {}", source, fuzzylite_reason(e)));
  }
  fl::fuzzylite::setLogging(logging);
  if (format == RuleFormat::fll) return rules_of_engine(*engine, source, softness);
  return rules_of_engine(*engine, source, softness, statements_of_text(text, format, source));
}

std::string rule_outputs_fld(const Genes& genes, const Settings& settings, std::string_view inputs,
                             const std::string& source) {
  const RuleBase rules(settings);
  std::string out = "e1 v2 e2";
  for (const RuleTableLayout& table : rule_tables()) out += fmt::format(" {}", table.name);
  out += '\n';
  std::size_t line_number = 0;
  std::size_t start = 0;
  while (start < inputs.size()) {
    std::size_t end = inputs.find('\n', start);
    if (end == std::string_view::npos) end = inputs.size();
    const std::string_view line = inputs.substr(start, end - start);
    start = end + 1;
    ++line_number;
    const std::vector<std::string_view> fields = split_numbers(line);
    if (fields.empty()) {
      out += '\n';  // fuzzylite keeps blank lines
      continue;
    }
    if (fields.front().front() == '#') continue;
    std::vector<double> x;
    for (std::string_view field : fields) {
      if (const std::optional<double> value = parse_finite(field)) x.push_back(*value);
    }
    if (x.size() != fields.size() && line_number == 1) {
      continue;  // a header, as fuzzylite takes a first line that is not all numbers
    }
    if (x.size() != 3 || fields.size() != 3) {
      throw InputError(
          fmt::format("{} line {}: a row is three numbers, e1 (mm), v2 (mm/s) and "
                      "e2 (mm), not '{}'",
                      source, line_number, line));
    }
    out += fmt::format("{} {} {}", format_number(x[0]), format_number(x[1]), format_number(x[2]));
    for (int t = 0; t < kTableCount; ++t) {
      const int input = static_cast<int>(rule_tables()[t].input);
      const double u = x[input] / kEngineUnitsPerSi;
      out += ' ' + format_number(rules.table_output(t, genes, u));
    }
    out += '\n';
  }
  return out;
}

}  // namespace deburr
