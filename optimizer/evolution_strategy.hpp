// The paper's evolution strategy (SPEC 7): roulette selection on max(score, 0),
// floating crossover from a random site, per-gene mutation, elitism and gene
// bounds. Every draw comes from the generation's own stream (random.hpp).
#pragma once

#include <span>

#include "optimizer/optimizer.hpp"
#include "optimizer/random.hpp"

namespace deburr {

struct EsConfig {
  int population = 10;
  int elite = 1;                       // best individuals copied unchanged
  double crossover_probability = 0.9;  // pc
  double mutation_probability = 0.03;  // per gene
  double mutation_step = 3;            // a mutation adds U(-step, step)
  double gene_min = -100;
  double gene_max = 100;
};

// The index a roulette draw picks from ranked fitness (constraints.hpp):
// fitness-proportional on max(score, 0), so never an infeasible individual;
// when no score is above 0, uniform over the feasible individuals (all of
// them without constraints), or with none feasible in proportion to
// 1 / (1 + violation).
int roulette(std::span<const double> fitness, Rng& rng);

// Floating crossover of parents a and b into two children (SPEC 7).
void floating_crossover(const Genes& a, const Genes& b, Rng& rng, Genes& child1, Genes& child2);

// Per-gene mutation, then clamping of every gene to [gene_min, gene_max].
void mutate(Genes& genes, const EsConfig& config, Rng& rng);

// Indices of the `count` best individuals, best first, ties to the lower index.
std::vector<int> best_indices(std::span<const double> fitness, int count);

class EvolutionStrategy : public Optimizer {
 public:
  // `initial` is the pool a population is seeded from (Table 1 for the paper).
  EvolutionStrategy(const EsConfig& config, std::uint64_t seed, std::span<const Genes> initial);

  Proposal ask() override;
  void tell(std::span<const double> fitness) override;
  nlohmann::json save_state() const override { return nlohmann::json::object(); }
  void restore(int generation, std::span<const Genes> population, std::span<const double> fitness,
               const nlohmann::json& state) override;

 private:
  Proposal initial_population();
  Proposal offspring();

  EsConfig config_;
  std::uint64_t seed_;
  std::vector<Genes> initial_;
  int next_generation_ = 0;
  std::vector<Genes> population_;  // the last generation told
  std::vector<double> fitness_;
  Proposal pending_;
};

}  // namespace deburr
