// CMA-ES (Hansen, "The CMA Evolution Strategy: A Tutorial"), as a second
// optimizer beside the paper's ES, behind the same ask/tell interface.
//
// Generation 0 evaluates the initial pool (Table 1); the search then starts
// from its best chromosome with step size `sigma` in table units and the
// identity covariance. Each later generation samples `lambda` chromosomes
// x = m + sigma B D z, z ~ N(0, I) from the generation's own random stream.
// Bounds: a sample outside [gene_min, gene_max] is projected onto the box,
// and the projected point is both evaluated and used in the update, so the
// distribution learns from what was evaluated. The state (mean, sigma, the
// upper triangle of C and both evolution paths) is saved after every
// generation, so a resumed run continues exactly.
//
// Restarts with a growing population (IPOP-CMA-ES, Auger & Hansen 2005),
// when `restarts` > 0: before sampling a generation, if the run's best has
// not improved for `restart_stall` generations of the current restart, the
// step has collapsed (sigma * max sqrt(diag C) < restart_tolx * the initial
// sigma) or C's condition number exceeds `restart_condition`, the search
// restarts from the best chromosome so far with the initial sigma, C = I,
// empty paths and the population times `population_factor`. The random
// stream stays the generation's own, so a restarted run is as reproducible
// as one without. The state then also holds the restart's number, its
// population, its first generation, the best so far and the stall count.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>

#include "optimizer/optimizer.hpp"

namespace deburr {

// The largest population a generation samples (cmaes.population's maximum):
// a restart's growth stops there.
inline constexpr int kMaxCmaesPopulation = 100000;

struct CmaesConfig {
  int lambda = 14;   // samples per generation: 4 + floor(3 ln 34)
  double sigma = 3;  // initial step size [table units]
  // IPOP restarts: at most `restarts` of them, each multiplying the
  // population by `population_factor` (rounded down).
  int restarts = 0;
  double population_factor = 2;
  // Generations of a restart without a better best that start the next;
  // 0: 10 + ceil(30 n / lambda), lambda the restart's population.
  int restart_stall = 0;
  double restart_tolx = 1e-12;      // of the initial sigma; 0: never
  double restart_condition = 1e14;  // of C: max eigenvalue / min eigenvalue
  double gene_min = -100;
  double gene_max = 100;
};

class CmaEs : public Optimizer {
 public:
  CmaEs(const CmaesConfig& config, std::uint64_t seed, std::span<const Genes> initial);

  Proposal ask() override;
  void tell(std::span<const double> fitness) override;
  nlohmann::json save_state() const override;
  void restore(int generation, std::span<const Genes> population, std::span<const double> fitness,
               const nlohmann::json& state) override;

  const Eigen::VectorXd& mean() const { return mean_; }
  // The restart that samples the next generation (0: the first search) and
  // its population.
  int restart() const { return restart_; }
  int population() const { return lambda_; }

 private:
  void set_population(int lambda);
  void start_from(std::span<const Genes> population, std::span<const double> fitness);
  void update(std::span<const Genes> population, std::span<const double> fitness);
  void track_best(std::span<const Genes> population, std::span<const double> fitness);
  void decompose();
  int stall_limit() const;
  bool restart_due() const;
  void restart_at(int generation);
  void restore_restart(const nlohmann::json& state);

  CmaesConfig config_;
  std::uint64_t seed_;
  std::vector<Genes> initial_;
  int next_generation_ = 0;
  Proposal pending_;

  // Strategy parameters (fixed by n and lambda, the current population).
  int lambda_;
  int mu_;
  Eigen::VectorXd weights_;
  double mu_eff_, c_sigma_, d_sigma_, c_c_, c_1_, c_mu_, chi_n_;

  // State.
  Eigen::VectorXd mean_;
  double sigma_;
  Eigen::MatrixXd C_;
  Eigen::VectorXd p_sigma_, p_c_;
  Eigen::MatrixXd B_;  // eigenvectors of C
  Eigen::VectorXd D_;  // square roots of its eigenvalues

  // Restarts.
  int restart_ = 0;           // the current one; 0: the first search
  int first_generation_ = 1;  // the first generation it sampled
  double best_fitness_ = 0;   // the run's best so far, and its genes
  Genes best_genes_{};
  int stalled_ = 0;  // generations of this restart since the best last improved
};

}  // namespace deburr
