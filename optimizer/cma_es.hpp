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
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>

#include "optimizer/optimizer.hpp"

namespace deburr {

struct CmaesConfig {
  int lambda = 14;   // samples per generation: 4 + floor(3 ln 34)
  double sigma = 3;  // initial step size [table units]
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

 private:
  void start_from(std::span<const Genes> population, std::span<const double> fitness);
  void update(std::span<const Genes> population, std::span<const double> fitness);
  void decompose();

  CmaesConfig config_;
  std::uint64_t seed_;
  std::vector<Genes> initial_;
  int next_generation_ = 0;
  Proposal pending_;

  // Strategy parameters (fixed by n and lambda).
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
};

}  // namespace deburr
