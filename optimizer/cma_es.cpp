#include "cma_es.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "optimizer/random.hpp"

namespace deburr {

namespace {

// The dimension of the search, n in the CMA-ES literature.
constexpr int kDimension = kGeneCount;

// A standard normal draw (Box-Muller on two uniforms of the stream).
double standard_normal(Rng& rng) {
  const double u1 = 1.0 - rng.u01();  // in (0, 1]
  const double u2 = rng.u01();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
}

Eigen::VectorXd to_vector(const Genes& genes) {
  return Eigen::Map<const Eigen::VectorXd>(genes.data(), kDimension);
}

nlohmann::json to_json(const Eigen::MatrixXd& m) {
  return std::vector<double>(m.data(), m.data() + m.size());
}

// C is exactly symmetric (symmetrised before each decomposition): its upper
// triangle, row by row, is all of it.
nlohmann::json upper_triangle_json(const Eigen::MatrixXd& m) {
  std::vector<double> values;
  for (int i = 0; i < m.rows(); ++i) {
    for (int j = i; j < m.cols(); ++j) values.push_back(m(i, j));
  }
  return values;
}

Eigen::MatrixXd symmetric_from_json(const nlohmann::json& json, int size) {
  std::vector<double> values = json.get<std::vector<double>>();
  if (static_cast<int>(values.size()) != size * (size + 1) / 2) {
    throw std::invalid_argument("bad CMA-ES state");
  }
  Eigen::MatrixXd m(size, size);
  std::size_t k = 0;
  for (int i = 0; i < size; ++i) {
    for (int j = i; j < size; ++j) m(i, j) = m(j, i) = values[k++];
  }
  return m;
}

Eigen::MatrixXd from_json(const nlohmann::json& json, int rows, int cols) {
  std::vector<double> values = json.get<std::vector<double>>();
  if (static_cast<int>(values.size()) != rows * cols)
    throw std::invalid_argument("bad CMA-ES state");
  return Eigen::Map<Eigen::MatrixXd>(values.data(), rows, cols);
}

}  // namespace

CmaEs::CmaEs(const CmaesConfig& config, std::uint64_t seed, std::span<const Genes> initial)
    : config_(config), seed_(seed), initial_(initial.begin(), initial.end()) {
  if (initial_.empty()) throw std::invalid_argument("CMA-ES needs an initial pool");
  set_population(config_.lambda);
  mean_ = Eigen::VectorXd::Zero(kDimension);
  sigma_ = config_.sigma;
  C_ = Eigen::MatrixXd::Identity(kDimension, kDimension);
  p_sigma_ = p_c_ = Eigen::VectorXd::Zero(kDimension);
  decompose();
}

void CmaEs::set_population(int lambda) {
  lambda_ = lambda;
  mu_ = lambda / 2;
  weights_.resize(mu_);
  // The tutorial's w'_i = ln((λ + 1) / 2) - ln i (its eq. 49); ln(μ + 1/2)
  // is the same only for an even λ.
  for (int i = 0; i < mu_; ++i) weights_[i] = std::log((lambda + 1) / 2.0) - std::log(i + 1.0);
  weights_ /= weights_.sum();
  mu_eff_ = 1.0 / weights_.squaredNorm();
  c_sigma_ = (mu_eff_ + 2) / (kDimension + mu_eff_ + 5);
  d_sigma_ = 1 + 2 * std::max(0.0, std::sqrt((mu_eff_ - 1) / (kDimension + 1)) - 1) + c_sigma_;
  c_c_ = (4 + mu_eff_ / kDimension) / (kDimension + 4 + 2 * mu_eff_ / kDimension);
  c_1_ = 2 / ((kDimension + 1.3) * (kDimension + 1.3) + mu_eff_);
  c_mu_ = std::min(
      1 - c_1_, 2 * (mu_eff_ - 2 + 1 / mu_eff_) / ((kDimension + 2) * (kDimension + 2) + mu_eff_));
  chi_n_ = std::sqrt(double(kDimension)) *
           (1 - 1.0 / (4 * kDimension) + 1.0 / (21.0 * kDimension * kDimension));
}

void CmaEs::decompose() {
  // Symmetrise first: rounding in the rank updates must not make C asymmetric.
  // (Evaluated into a temporary: C_ appears transposed on the right.)
  C_ = ((C_ + C_.transpose()) / 2).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(C_);
  B_ = eigen.eigenvectors();
  D_ = eigen.eigenvalues().cwiseMax(1e-20).cwiseSqrt();
}

int CmaEs::stall_limit() const {
  if (config_.restart_stall > 0) return config_.restart_stall;
  return 10 + (30 * kDimension + lambda_ - 1) / lambda_;  // 10 + ceil(30 n / lambda)
}

bool CmaEs::restart_due() const {
  if (restart_ >= config_.restarts) return false;
  const double largest_step = sigma_ * std::sqrt(C_.diagonal().maxCoeff());
  const double condition = std::pow(D_.maxCoeff() / D_.minCoeff(), 2);
  return stalled_ >= stall_limit() || largest_step < config_.restart_tolx * config_.sigma ||
         condition > config_.restart_condition;
}

// The next search samples from `generation` on: from the best so far, with
// the initial sigma, C = I, empty paths and a larger population.
void CmaEs::restart_at(int generation) {
  ++restart_;
  first_generation_ = generation;
  stalled_ = 0;
  const double grown = std::floor(lambda_ * config_.population_factor);
  set_population(static_cast<int>(std::min<double>(grown, kMaxCmaesPopulation)));
  mean_ = to_vector(best_genes_);
  sigma_ = config_.sigma;
  C_ = Eigen::MatrixXd::Identity(kDimension, kDimension);
  p_sigma_ = p_c_ = Eigen::VectorXd::Zero(kDimension);
  decompose();
}

Proposal CmaEs::ask() {
  Proposal p{next_generation_, {}, {}};
  if (next_generation_ == 0) {
    p.population = initial_;
  } else {
    if (restart_due()) restart_at(next_generation_);
    Rng rng = Rng::for_generation(seed_, next_generation_);
    for (int k = 0; k < lambda_; ++k) {
      Eigen::VectorXd z(kDimension);
      for (int i = 0; i < kDimension; ++i) z[i] = standard_normal(rng);
      const Eigen::VectorXd x = mean_ + sigma_ * (B_ * D_.cwiseProduct(z));
      Genes genes{};
      for (int i = 0; i < kDimension; ++i)
        genes[i] = std::clamp(x[i], config_.gene_min, config_.gene_max);
      p.population.push_back(genes);
    }
  }
  p.carried_from.assign(p.population.size(), -1);
  pending_ = p;
  return p;
}

void CmaEs::start_from(std::span<const Genes> population, std::span<const double> fitness) {
  const auto best = std::max_element(fitness.begin(), fitness.end()) - fitness.begin();
  mean_ = to_vector(population[best]);
  best_fitness_ = fitness[best];
  best_genes_ = population[best];
}

void CmaEs::track_best(std::span<const Genes> population, std::span<const double> fitness) {
  const auto best = std::max_element(fitness.begin(), fitness.end()) - fitness.begin();
  if (fitness[best] > best_fitness_) {
    best_fitness_ = fitness[best];
    best_genes_ = population[best];
    stalled_ = 0;
  } else {
    ++stalled_;
  }
}

void CmaEs::update(std::span<const Genes> population, std::span<const double> fitness) {
  std::vector<int> order(population.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return fitness[a] > fitness[b]; });

  Eigen::MatrixXd y(kDimension, mu_);  // steps of the mu best, in units of sigma
  for (int i = 0; i < mu_; ++i) y.col(i) = (to_vector(population[order[i]]) - mean_) / sigma_;
  const Eigen::VectorXd y_w = y * weights_;
  mean_ += sigma_ * y_w;

  // C^(-1/2) y_w = B D^-1 B^T y_w.
  const Eigen::VectorXd c_inv_sqrt_y = B_ * (B_.transpose() * y_w).cwiseQuotient(D_);
  p_sigma_ =
      (1 - c_sigma_) * p_sigma_ + std::sqrt(c_sigma_ * (2 - c_sigma_) * mu_eff_) * c_inv_sqrt_y;
  // Hansen's tutorial: ||p_sigma|| / sqrt(1 - (1 - c_sigma)^(2 g)) with g the
  // updates so far, this one included, since the paths were last empty: the
  // search's (or restart's) first generation makes the first. Generation 0
  // (Table 1) makes none, so without restarts the update of generation g is
  // the g-th.
  const double updates = pending_.generation - first_generation_ + 1;
  const double norm_ratio =
      p_sigma_.norm() / std::sqrt(1 - std::pow(1 - c_sigma_, 2 * updates)) / chi_n_;
  const bool h_sigma = norm_ratio < 1.4 + 2.0 / (kDimension + 1);
  p_c_ = (1 - c_c_) * p_c_ + (h_sigma ? std::sqrt(c_c_ * (2 - c_c_) * mu_eff_) : 0.0) * y_w;

  const double delta_h = h_sigma ? 0.0 : c_c_ * (2 - c_c_);
  Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(kDimension, kDimension);
  for (int i = 0; i < mu_; ++i) rank_mu += weights_[i] * y.col(i) * y.col(i).transpose();
  C_ = (1 - c_1_ - c_mu_) * C_ + c_1_ * (p_c_ * p_c_.transpose() + delta_h * C_) + c_mu_ * rank_mu;
  sigma_ *= std::exp((c_sigma_ / d_sigma_) * (p_sigma_.norm() / chi_n_ - 1));
  decompose();
}

void CmaEs::tell(std::span<const double> fitness) {
  if (fitness.size() != pending_.population.size()) {
    throw std::invalid_argument("tell() needs one fitness per individual");
  }
  next_generation_ = pending_.generation + 1;
  if (pending_.generation == 0) {
    start_from(pending_.population, fitness);
  } else {
    update(pending_.population, fitness);
    track_best(pending_.population, fitness);
  }
}

nlohmann::json CmaEs::save_state() const {
  nlohmann::json state = {{"mean", to_json(mean_)},
                          {"sigma", sigma_},
                          {"C_upper", upper_triangle_json(C_)},
                          {"p_sigma", to_json(p_sigma_)},
                          {"p_c", to_json(p_c_)}};
  // Without restarts the state is what it was before they existed.
  if (config_.restarts > 0) {
    state["restart"] = restart_;
    state["population"] = lambda_;
    state["first_generation"] = first_generation_;
    state["best"] = best_fitness_;
    state["best_genes"] = std::vector<double>(best_genes_.begin(), best_genes_.end());
    state["stalled"] = stalled_;
  }
  return state;
}

void CmaEs::restore(int generation, std::span<const Genes>, std::span<const double>,
                    const nlohmann::json& state) {
  mean_ = from_json(state.at("mean"), kDimension, 1);
  sigma_ = state.at("sigma").get<double>();
  C_ = symmetric_from_json(state.at("C_upper"), kDimension);
  p_sigma_ = from_json(state.at("p_sigma"), kDimension, 1);
  p_c_ = from_json(state.at("p_c"), kDimension, 1);
  if (config_.restarts > 0) restore_restart(state);
  decompose();
  next_generation_ = generation + 1;
}

void CmaEs::restore_restart(const nlohmann::json& state) {
  restart_ = state.at("restart").get<int>();
  const int lambda = state.at("population").get<int>();
  if (restart_ < 0 || restart_ > config_.restarts || lambda < 2 || lambda > kMaxCmaesPopulation) {
    throw std::invalid_argument("bad CMA-ES state");
  }
  set_population(lambda);
  first_generation_ = state.at("first_generation").get<int>();
  best_fitness_ = state.at("best").get<double>();
  const Eigen::VectorXd best = from_json(state.at("best_genes"), kDimension, 1);
  std::copy(best.data(), best.data() + kDimension, best_genes_.begin());
  stalled_ = state.at("stalled").get<int>();
}

}  // namespace deburr
