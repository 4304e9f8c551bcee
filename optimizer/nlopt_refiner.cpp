#include "nlopt_refiner.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <array>
#include <vector>

#include "core/input_error.hpp"

namespace deburr {

namespace {

struct Algorithm {
  std::string_view name;
  nlopt::algorithm id;
};

constexpr std::array<Algorithm, 8> kAlgorithms = {{
    {"LN_BOBYQA", nlopt::LN_BOBYQA},
    {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD},
    {"LN_SBPLX", nlopt::LN_SBPLX},
    {"LN_COBYLA", nlopt::LN_COBYLA},
    {"LN_PRAXIS", nlopt::LN_PRAXIS},
    {"GN_ESCH", nlopt::GN_ESCH},
    {"GN_CRS2_LM", nlopt::GN_CRS2_LM},
    {"GN_ISRES", nlopt::GN_ISRES},
}};

// The names alone, for refine_algorithms()'s span.
constexpr auto kAlgorithmNames = [] {
  std::array<std::string_view, kAlgorithms.size()> names;
  for (std::size_t i = 0; i < kAlgorithms.size(); ++i) names[i] = kAlgorithms[i].name;
  return names;
}();

std::string result_name(nlopt::result result) {
  switch (result) {
    case nlopt::FAILURE:
      return "FAILURE";
    case nlopt::INVALID_ARGS:
      return "INVALID_ARGS";
    case nlopt::OUT_OF_MEMORY:
      return "OUT_OF_MEMORY";
    case nlopt::ROUNDOFF_LIMITED:
      return "ROUNDOFF_LIMITED";
    case nlopt::FORCED_STOP:
      return "FORCED_STOP";
    case nlopt::SUCCESS:
      return "SUCCESS";
    case nlopt::STOPVAL_REACHED:
      return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED:
      return "FTOL_REACHED";
    case nlopt::XTOL_REACHED:
      return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED:
      return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED:
      return "MAXTIME_REACHED";
    default:
      return "UNKNOWN";
  }
}

// The objective NLopt calls: one chromosome on all the problem's cases.
struct RefineObjective {
  const Problem& problem;
  PopulationEvaluator& evaluator;
  RefinementObserver& observer;
  const std::atomic<bool>& interrupt;
  nlopt::opt* opt = nullptr;
  std::vector<EvaluationResult> results;
  RefineResult best;

  double operator()(const std::vector<double>& x) {
    if (interrupt.load()) {
      opt->force_stop();
      return best.best_fitness;
    }
    Genes genes{};
    std::copy(x.begin(), x.end(), genes.begin());
    evaluator.evaluate(std::span(&genes, 1), results);
    const double fitness = problem.ranked_fitness(results);
    if (best.evaluations == 0) best.start_fitness = fitness;
    if (best.evaluations == 0 || fitness > best.best_fitness) {
      best.best_fitness = fitness;
      best.best = genes;
    }
    ++best.evaluations;
    observer.on_evaluation(best.evaluations, genes, fitness, best.best_fitness);
    return fitness;
  }

  static double call(const std::vector<double>& x, std::vector<double>&, void* self) {
    return (*static_cast<RefineObjective*>(self))(x);
  }
};

}  // namespace

std::span<const std::string_view> refine_algorithms() { return kAlgorithmNames; }

void RefineConfig::validate() const {
  if (std::find(kAlgorithmNames.begin(), kAlgorithmNames.end(), algorithm) ==
      kAlgorithmNames.end()) {
    std::string names;
    for (std::string_view name : kAlgorithmNames)
      names += (names.empty() ? "" : ", ") + std::string(name);
    throw InputError("unknown algorithm '" + algorithm + "': use one of " + names);
  }
  if (max_evals < 1 || max_evals > 10000000) {
    throw InputError("--max-evals must be in [1, 10000000], not " + std::to_string(max_evals));
  }
  if (!(step > 0) || step > gene_max - gene_min) {
    throw InputError("--step must be above 0 and at most the gene range");
  }
}

RefineResult refine(const Problem& problem, PopulationEvaluator& evaluator, const Genes& start,
                    const RefineConfig& config, RefinementObserver& observer,
                    const std::atomic<bool>& interrupt) {
  config.validate();
  auto algorithm = std::find_if(kAlgorithms.begin(), kAlgorithms.end(),
                                [&](const Algorithm& a) { return a.name == config.algorithm; });
  nlopt::opt opt(algorithm->id, kGeneCount);
  opt.set_lower_bounds(std::vector<double>(kGeneCount, config.gene_min));
  opt.set_upper_bounds(std::vector<double>(kGeneCount, config.gene_max));
  opt.set_maxeval(config.max_evals);
  opt.set_initial_step(config.step);
  // The global algorithms draw from NLopt's own generator: seed it, so a
  // refinement is repeatable.
  nlopt::srand(config.seed);

  RefineObjective objective{problem,  evaluator,
                            observer, interrupt,
                            &opt,     std::vector<EvaluationResult>(problem.case_count()),
                            {}};
  opt.set_max_objective(RefineObjective::call, &objective);
  std::vector<double> x(kGeneCount);
  for (int i = 0; i < kGeneCount; ++i)
    x[i] = std::clamp(start[i], config.gene_min, config.gene_max);
  double value = 0;
  std::string code;
  try {
    code = result_name(opt.optimize(x, value));
  } catch (const nlopt::forced_stop&) {
    code = "FORCED_STOP";
  } catch (const nlopt::roundoff_limited&) {
    code = "ROUNDOFF_LIMITED";
  } catch (const std::exception& e) {
    code = std::string("FAILURE: ") + e.what();
  }
  RefineResult result = objective.best;
  result.return_code = code;
  return result;
}

}  // namespace deburr
