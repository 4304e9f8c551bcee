#include "evolution_strategy.hpp"

#include <algorithm>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "optimizer/constraints.hpp"

namespace deburr {

namespace {

// The index a draw of u01() * total lands on, with individual i weighing
// weights[i] >= 0 and total their sum in order; none, drawing nothing, when
// no weight is above 0.
std::optional<int> proportional_draw(std::span<const double> weights, Rng& rng) {
  double total = 0;
  for (double w : weights) total += w;
  if (!(total > 0)) return std::nullopt;
  const double u = rng.u01() * total;
  double running = 0;
  int last_positive = 0;
  for (int i = 0; i < static_cast<int>(weights.size()); ++i) {
    if (weights[i] > 0) last_positive = i;
    running += weights[i];
    if (running > u) return i;
  }
  return last_positive;  // rounding left no running sum above u
}

// Each individual's weight f(ranked fitness), in order.
template <class Weight>
std::vector<double> weights_of(std::span<const double> fitness, Weight weight) {
  std::vector<double> weights;
  weights.reserve(fitness.size());
  for (double f : fitness) weights.push_back(weight(f));
  return weights;
}

}  // namespace

int roulette(std::span<const double> fitness, Rng& rng) {
  const auto score_weight = [](double f) { return std::max(f, 0.0); };
  if (std::optional<int> drawn = proportional_draw(weights_of(fitness, score_weight), rng)) {
    return *drawn;
  }
  std::vector<int> feasible;
  for (int i = 0; i < static_cast<int>(fitness.size()); ++i) {
    if (is_feasible_rank(fitness[i])) feasible.push_back(i);
  }
  // Without constraints every individual is feasible: SPEC's uniform draw.
  if (!feasible.empty()) return feasible[rng.below(static_cast<int>(feasible.size()))];
  const auto violation_weight = [](double f) { return 1 / (1 + violation_of_rank(f)); };
  return *proportional_draw(weights_of(fitness, violation_weight), rng);
}

void floating_crossover(const Genes& a, const Genes& b, Rng& rng, Genes& child1, Genes& child2) {
  child1 = a;
  child2 = b;
  const int site = rng.below(kGeneCount);
  for (int j = site; j < kGeneCount; ++j) {
    const double aj = rng.uniform(2, 5);
    const double bj = rng.uniform(2, 5);
    child1[j] = a[j] + (b[j] - a[j]) / aj;
    child2[j] = b[j] + (a[j] - b[j]) / bj;
  }
}

void mutate(Genes& genes, const EsConfig& config, Rng& rng) {
  for (double& gene : genes) {
    if (rng.u01() < config.mutation_probability) {
      gene += rng.uniform(-config.mutation_step, config.mutation_step);
    }
    gene = std::clamp(gene, config.gene_min, config.gene_max);
  }
}

std::vector<int> best_indices(std::span<const double> fitness, int count) {
  std::vector<int> order(fitness.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return fitness[a] > fitness[b]; });
  order.resize(std::min<std::size_t>(count, order.size()));
  return order;
}

EvolutionStrategy::EvolutionStrategy(const EsConfig& config, std::uint64_t seed,
                                     std::span<const Genes> initial)
    : config_(config), seed_(seed), initial_(initial.begin(), initial.end()) {
  if (initial_.empty()) throw std::invalid_argument("the ES needs an initial pool");
}

Proposal EvolutionStrategy::ask() {
  pending_ = next_generation_ == 0 ? initial_population() : offspring();
  return pending_;
}

Proposal EvolutionStrategy::initial_population() {
  Rng rng = Rng::for_generation(seed_, 0);
  const int pool = static_cast<int>(initial_.size());
  Proposal p{0, {}, std::vector<int>(config_.population, -1)};
  for (int i = 0; i < config_.population; ++i) {
    if (i < pool) {
      p.population.push_back(initial_[i]);
      continue;
    }
    // Beyond the pool: a pool chromosome with every gene shifted.
    Genes genes = initial_[rng.below(pool)];
    for (double& gene : genes) {
      gene = std::clamp(gene + rng.uniform(-3, 3), config_.gene_min, config_.gene_max);
    }
    p.population.push_back(genes);
  }
  return p;
}

Proposal EvolutionStrategy::offspring() {
  Rng rng = Rng::for_generation(seed_, next_generation_);
  const int n = config_.population;
  Proposal p{next_generation_, {}, {}};
  for (int index : best_indices(fitness_, std::min(config_.elite, n))) {
    p.population.push_back(population_[index]);
    p.carried_from.push_back(index);
  }
  while (static_cast<int>(p.population.size()) < n) {
    const Genes& a = population_[roulette(fitness_, rng)];
    const Genes& b = population_[roulette(fitness_, rng)];
    Genes child1 = a, child2 = b;
    if (rng.u01() < config_.crossover_probability) floating_crossover(a, b, rng, child1, child2);
    mutate(child1, config_, rng);
    mutate(child2, config_, rng);
    p.population.push_back(child1);
    p.carried_from.push_back(-1);
    if (static_cast<int>(p.population.size()) < n) {
      p.population.push_back(child2);
      p.carried_from.push_back(-1);
    }
  }
  return p;
}

void EvolutionStrategy::tell(std::span<const double> fitness) {
  if (fitness.size() != pending_.population.size()) {
    throw std::invalid_argument("tell() needs one fitness per individual");
  }
  population_ = pending_.population;
  fitness_.assign(fitness.begin(), fitness.end());
  next_generation_ = pending_.generation + 1;
}

void EvolutionStrategy::restore(int generation, std::span<const Genes> population,
                                std::span<const double> fitness, const nlohmann::json&) {
  if (population.size() != fitness.size() ||
      static_cast<int>(population.size()) != config_.population) {
    throw std::invalid_argument("restore() needs the stored population and its fitness");
  }
  population_.assign(population.begin(), population.end());
  fitness_.assign(fitness.begin(), fitness.end());
  next_generation_ = generation + 1;
}

}  // namespace deburr
