#include "rule_influence.hpp"

#include <algorithm>
#include <cmath>

namespace deburr {

double RuleInfluence::influence() const { return std::max(std::abs(up), std::abs(down)); }

InfluenceReport rule_influence(const Problem& problem, PopulationEvaluator& evaluator,
                               const Genes& genes, double shift, double gene_min, double gene_max) {
  // Batch: the chromosome itself, then +shift and -shift of every table and
  // of every single rule.
  std::vector<RuleInfluence> rules;
  std::vector<Genes> batch = {genes};
  auto perturbed = [&](int first, int count, double by) {
    Genes g = genes;
    for (int i = first; i < first + count; ++i) g[i] = std::clamp(g[i] + by, gene_min, gene_max);
    return g;
  };
  for (int t = 0; t < kTableCount; ++t) {
    const RuleTableLayout& layout = rule_tables()[t];
    rules.push_back({t, -1});
    batch.push_back(perturbed(layout.first_gene, layout.regions, shift));
    batch.push_back(perturbed(layout.first_gene, layout.regions, -shift));
    for (int r = 0; r < layout.regions; ++r) {
      rules.push_back({t, r});
      batch.push_back(perturbed(layout.first_gene + r, 1, shift));
      batch.push_back(perturbed(layout.first_gene + r, 1, -shift));
    }
  }
  const int cases = problem.case_count();
  std::vector<EvaluationResult> results(batch.size() * cases);
  evaluator.evaluate(batch, results);
  auto fitness = [&](std::size_t i) {
    return problem.fitness(std::span(results).subspan(i * cases, cases));
  };
  InfluenceReport report{fitness(0), {}};
  for (std::size_t k = 0; k < rules.size(); ++k) {
    rules[k].up = fitness(1 + 2 * k) - report.fitness;
    rules[k].down = fitness(2 + 2 * k) - report.fitness;
  }
  std::stable_sort(rules.begin(), rules.end(), [](const RuleInfluence& a, const RuleInfluence& b) {
    return a.influence() > b.influence();
  });
  report.rules = std::move(rules);
  return report;
}

}  // namespace deburr
