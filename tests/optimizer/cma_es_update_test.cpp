// The CMA-ES update, checked against an independent implementation of
// Hansen's "The CMA Evolution Strategy: A Tutorial" (arXiv:1604.00772;
// equation numbers are the tutorial's). The reference below is written from
// the tutorial's equations, with Eigen, and never calls the project's update:
// it is given only what the optimizer shows to its driver (the populations of
// ask() and the fitness told back) and keeps its own copy of the state (mean,
// sigma, C, both paths) from generation 0 on. After every update the
// optimizer's saved state (save_state(), the only public view of C and of the
// paths) must agree with it.
//
// Choices fixed by docs/MODEL.md ("CMA-ES"; SPEC.md has no CMA-ES section),
// where they narrow the tutorial:
// - generation 0 evaluates the ten Table-1 chromosomes and makes no update:
//   the mean starts at the best of them (ties: the lower index), sigma at
//   `cmaes.sigma`, C = I, p_sigma = p_c = 0;
// - positive weights only ("mu = lambda/2 with the standard logarithmic
//   weights"): the tutorial's default negative weights for ranks mu+1 ... lambda
//   ((50)-(53), "active" CMA) are not used, so sum w_j = 1 in (47) and
//   w°_i = w_i in (46);
// - bounds by projection (SPEC 5 bounds the genes; MODEL.md "Bounds, by
//   projection"): a sample outside [gene_min, gene_max] is clamped, and the
//   clamped point is both evaluated and used in the update. ask() returns the
//   clamped points, so the reference takes its y_{i:lambda} from exactly those.
// - fitness is maximised; the tutorial minimises f, so ranks are by fitness
//   descending (the chosen fitness values have no ties).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <numeric>
#include <vector>

#include "core/rule_layout.hpp"
#include "optimizer/job.hpp"
#include "optimizer/optimizer.hpp"

namespace deburr {
namespace {

constexpr int n = kGeneCount;

// Relative tolerance, against the largest entry of each expected quantity.
// The reference and the optimizer compute the same real numbers in a
// different order of operations (sums over mu = 7 terms and n = 34 genes, an
// eigendecomposition of a C close to I in these few updates), so they differ
// by rounding only: at most 1.2e-15 relative in these tests. Any error in a
// formula or a constant (a wrong exponent, weight, learning rate, or the
// wrong mean in y) moves the results by far more (1e-4 and up); 1e-12 leaves
// a thousandfold margin for rounding on other compilers and flags.
constexpr double kTolerance = 1e-12;

Eigen::VectorXd to_vector(const Genes& genes) {
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = genes[i];
  return v;
}

// One CMA-ES as the tutorial states it, for dimension n and population lambda.
struct TutorialCmaEs {
  TutorialCmaEs(int lambda_, double sigma0, const Eigen::VectorXd& m0) : lambda(lambda_) {
    // (48): mu = floor(lambda / 2).
    mu = lambda / 2;
    // (49): w'_i = ln((lambda + 1) / 2) - ln i, i = 1 ... mu (the positive
    // ones; see the note above on negative weights), normalised to sum to 1 (53).
    w.resize(mu);
    for (int i = 1; i <= mu; ++i) w[i - 1] = std::log((lambda + 1) / 2.0) - std::log(double(i));
    w /= w.sum();
    // mu_eff = (sum |w_i|)^2 / sum w_i^2 (Sect. 3.1; sum w_i = 1).
    mu_eff = 1.0 / w.dot(w);
    // (55)
    c_sigma = (mu_eff + 2) / (n + mu_eff + 5);
    d_sigma = 1 + 2 * std::max(0.0, std::sqrt((mu_eff - 1) / (n + 1)) - 1) + c_sigma;
    // (56)
    c_c = (4 + mu_eff / n) / (n + 4 + 2 * mu_eff / n);
    // (57), alpha_cov = 2
    const double alpha_cov = 2;
    c_1 = alpha_cov / ((n + 1.3) * (n + 1.3) + mu_eff);
    // (58)
    c_mu = std::min(1 - c_1, alpha_cov * (mu_eff - 2 + 1 / mu_eff) /
                                 ((n + 2) * (n + 2) + alpha_cov * mu_eff / 2));
    // E||N(0, I)|| ~ sqrt(n) (1 - 1/(4n) + 1/(21 n^2)) (text after (44)).
    chi_n = std::sqrt(double(n)) * (1 - 1.0 / (4 * n) + 1.0 / (21.0 * n * n));

    m = m0;
    sigma = sigma0;
    C = Eigen::MatrixXd::Identity(n, n);
    p_sigma = Eigen::VectorXd::Zero(n);
    p_c = Eigen::VectorXd::Zero(n);
  }

  // One generation's update from its (clamped) samples and their fitness.
  void update(const std::vector<Genes>& x, const std::vector<double>& fitness) {
    // Ranking: x_{i:lambda} is the i-th best (highest fitness).
    std::vector<int> rank(x.size());
    std::iota(rank.begin(), rank.end(), 0);
    std::stable_sort(rank.begin(), rank.end(),
                     [&](int a, int b) { return fitness[a] > fitness[b]; });

    // y_{i:lambda} = (x_{i:lambda} - m) / sigma, from (40) with the old m, sigma.
    std::vector<Eigen::VectorXd> y;
    for (int i = 0; i < mu; ++i) y.push_back((to_vector(x[rank[i]]) - m) / sigma);

    // (41): <y>_w = sum_{i=1}^{mu} w_i y_{i:lambda}
    Eigen::VectorXd y_w = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < mu; ++i) y_w += w[i] * y[i];

    // (42), c_m = 1 (54): m <- m + c_m sigma <y>_w
    const double c_m = 1;
    m = m + c_m * sigma * y_w;

    // C^(-1/2) = B D^(-1) B^T, from the eigendecomposition C = B D^2 B^T of
    // the C the samples were drawn with.
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(C);
    const Eigen::MatrixXd& B = eigen.eigenvectors();
    const Eigen::VectorXd d_inv = eigen.eigenvalues().cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd C_inv_sqrt = B * d_inv.asDiagonal() * B.transpose();

    // (43): p_sigma <- (1 - c_sigma) p_sigma
    //                  + sqrt(c_sigma (2 - c_sigma) mu_eff) C^(-1/2) <y>_w
    p_sigma =
        (1 - c_sigma) * p_sigma + std::sqrt(c_sigma * (2 - c_sigma) * mu_eff) * (C_inv_sqrt * y_w);

    // h_sigma (text after (45)): 1 if ||p_sigma|| / sqrt(1 - (1 - c_sigma)^(2(g+1)))
    // < (1.4 + 2/(n+1)) E||N(0, I)||, g the generation counter of the tutorial,
    // which starts at 0 with the first update: g + 1 is the number of updates
    // so far, this one included.
    ++updates;
    const double lhs = p_sigma.norm() / std::sqrt(1 - std::pow(1 - c_sigma, 2.0 * updates));
    const double rhs = (1.4 + 2.0 / (n + 1)) * chi_n;
    h_sigma_margin = std::abs(lhs - rhs) / rhs;
    h_sigma = lhs < rhs ? 1 : 0;

    // (45): p_c <- (1 - c_c) p_c + h_sigma sqrt(c_c (2 - c_c) mu_eff) <y>_w
    p_c = (1 - c_c) * p_c + h_sigma * std::sqrt(c_c * (2 - c_c) * mu_eff) * y_w;

    // (47): C <- (1 + c_1 delta(h_sigma) - c_1 - c_mu sum w_j) C
    //            + c_1 p_c p_c^T + c_mu sum_i w°_i y_{i:lambda} y_{i:lambda}^T,
    // delta(h_sigma) = (1 - h_sigma) c_c (2 - c_c), sum w_j = 1, w°_i = w_i (46).
    const double delta = (1 - h_sigma) * c_c * (2 - c_c);
    Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < mu; ++i) rank_mu += w[i] * (y[i] * y[i].transpose());
    C = (1 + c_1 * delta - c_1 - c_mu * w.sum()) * C + c_1 * (p_c * p_c.transpose()) +
        c_mu * rank_mu;

    // (44): sigma <- sigma exp(c_sigma / d_sigma (||p_sigma|| / E||N(0, I)|| - 1))
    sigma = sigma * std::exp(c_sigma / d_sigma * (p_sigma.norm() / chi_n - 1));
  }

  int lambda, mu;
  Eigen::VectorXd w;
  double mu_eff, c_sigma, d_sigma, c_c, c_1, c_mu, chi_n;

  Eigen::VectorXd m;
  double sigma;
  Eigen::MatrixXd C;
  Eigen::VectorXd p_sigma, p_c;
  int updates = 0;
  double h_sigma = 1;
  double h_sigma_margin = 0;  // |lhs - rhs| / rhs of the last h_sigma test
};

Eigen::VectorXd vector_from(const nlohmann::json& json) {
  const std::vector<double> values = json.get<std::vector<double>>();
  EXPECT_EQ(static_cast<int>(values.size()), n);
  return Eigen::Map<const Eigen::VectorXd>(values.data(), n);
}

// save_state() keeps C as its upper triangle, row by row.
Eigen::MatrixXd matrix_from_upper(const nlohmann::json& json) {
  const std::vector<double> values = json.get<std::vector<double>>();
  EXPECT_EQ(static_cast<int>(values.size()), n * (n + 1) / 2);
  Eigen::MatrixXd c(n, n);
  std::size_t k = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) c(i, j) = c(j, i) = values.at(k++);
  }
  return c;
}

void expect_close(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected, const char* what,
                  int generation) {
  const double scale = expected.cwiseAbs().maxCoeff();
  const double error = (actual - expected).cwiseAbs().maxCoeff();
  EXPECT_LE(error, kTolerance * scale)
      << what << " after generation " << generation << ": largest difference " << error
      << ", largest expected entry " << scale;
}

// The optimizer's saved state after generation `g` against the reference's.
void expect_state_of(const Optimizer& cma, const TutorialCmaEs& ref, int g) {
  const nlohmann::json s = cma.save_state();
  expect_close(vector_from(s.at("mean")), ref.m, "mean", g);
  expect_close(vector_from(s.at("p_sigma")), ref.p_sigma, "p_sigma", g);
  expect_close(vector_from(s.at("p_c")), ref.p_c, "p_c", g);
  expect_close(matrix_from_upper(s.at("C_upper")), ref.C, "C", g);
  const double sigma = s.at("sigma").get<double>();
  EXPECT_LE(std::abs(sigma - ref.sigma), kTolerance * ref.sigma)
      << "sigma after generation " << g << ": " << sigma << " against " << ref.sigma;
}

using FitnessOf = std::function<std::vector<double>(int generation, const Proposal&)>;

struct Outcome {
  int updates = 0;
  int stalls = 0;  // updates with h_sigma = 0
};

// Runs the job's CMA-ES (built as the driver builds it) for `generations`
// generations after generation 0, checking the state after every update.
Outcome run_and_compare(const Job& job, const std::vector<double>& fitness0,
                        const FitnessOf& fitness_of, int generations) {
  Outcome outcome;
  std::unique_ptr<Optimizer> cma = make_optimizer(job);

  // Generation 0: Table 1, no update; the mean starts at the best.
  const Proposal p0 = cma->ask();
  EXPECT_EQ(p0.generation, 0);
  EXPECT_EQ(p0.population, table1_chromosomes());
  cma->tell(fitness0);
  const auto best = std::max_element(fitness0.begin(), fitness0.end()) - fitness0.begin();
  TutorialCmaEs ref(job.cmaes.lambda, job.cmaes.sigma, to_vector(p0.population.at(best)));

  const nlohmann::json s0 = cma->save_state();
  expect_close(vector_from(s0.at("mean")), ref.m, "mean", 0);
  EXPECT_EQ(s0.at("sigma").get<double>(), ref.sigma);
  EXPECT_EQ(matrix_from_upper(s0.at("C_upper")), ref.C);

  for (int g = 1; g <= generations; ++g) {
    const Proposal p = cma->ask();
    EXPECT_EQ(p.generation, g);
    EXPECT_EQ(static_cast<int>(p.population.size()), job.cmaes.lambda);
    for (const Genes& genes : p.population) {
      for (double gene : genes) {
        EXPECT_GE(gene, job.settings.gene_min);
        EXPECT_LE(gene, job.settings.gene_max);
      }
    }
    const std::vector<double> fitness = fitness_of(g, p);
    cma->tell(fitness);

    if (g >= 2) {  // the old paths enter this update
      EXPECT_GT(ref.p_sigma.norm(), 0);
      if (outcome.stalls < outcome.updates) {
        EXPECT_GT(ref.p_c.norm(), 0);
      }
    }
    ref.update(p.population, fitness);
    // A decision this close to its threshold would be decided by rounding.
    EXPECT_GT(ref.h_sigma_margin, 1e-9) << "generation " << g;
    ++outcome.updates;
    if (ref.h_sigma == 0) ++outcome.stalls;

    expect_state_of(*cma, ref, g);
  }
  return outcome;
}

Job cmaes_job() {
  Job job;
  job.optimizer = OptimizerKind::cmaes;
  return job;
}

const std::vector<double> kTable1Fitness = {11.0, 14.5, 9.2, 17.3, 12.8,
                                            10.1, 16.0, 8.4, 13.7, 15.2};

// Fixed fitness vectors for lambda = 14, one per generation 1, 2, 3.
const std::vector<std::vector<double>> kFixedFitness = {
    {0.3, 5.2, -1.0, 2.7, 4.4, 0.9, 3.3, -2.5, 1.8, 6.1, 0.1, 2.2, -0.7, 3.9},
    {7.5, -3.0, 1.1, 0.4, 2.9, 5.8, -0.2, 4.7, 3.6, 1.9, 6.6, -1.4, 0.8, 2.5},
    {-0.6, 1.3, 4.1, 6.9, -2.2, 0.5, 3.0, 2.4, 5.5, -1.1, 1.7, 7.2, 0.2, 3.8},
};

std::vector<double> fixed_fitness(int generation, const Proposal&) {
  return kFixedFitness.at(generation - 1);
}

// Selection along one direction every time: p_sigma grows until h_sigma = 0.
std::vector<double> linear_fitness(int, const Proposal& p) {
  std::vector<double> fitness;
  for (const Genes& genes : p.population) {
    double f = 0;
    for (int i = 0; i < n; ++i) f += (i % 3 == 0 ? -1.0 : 0.5) * genes[i];
    fitness.push_back(f);
  }
  return fitness;
}

// The driver's default job with optimizer = "cmaes" (lambda 14, sigma 3,
// bounds +-100): three updates with fixed fitness vectors.
TEST(CmaEsUpdate, MatchesTheTutorialWithFixedFitness) {
  const Outcome outcome = run_and_compare(cmaes_job(), kTable1Fitness, fixed_fitness, 3);
  EXPECT_EQ(outcome.updates, 3);
  EXPECT_EQ(outcome.stalls, 0);  // so p_c != 0 from the second update on
}

// Samples far outside narrow bounds: most genes are clamped, and the clamped
// points (as ask() returns them) drive the update.
TEST(CmaEsUpdate, MatchesTheTutorialOnClampedSamples) {
  Job job = cmaes_job();
  job.seed = 7;
  job.cmaes.sigma = 8;
  job.settings.gene_min = -12;
  job.settings.gene_max = 12;
  int clamped = 0;
  auto fitness_of = [&](int generation, const Proposal& p) {
    for (const Genes& genes : p.population) {
      for (double gene : genes) clamped += gene == -12 || gene == 12;
    }
    return fixed_fitness(generation, p);
  };
  run_and_compare(job, kTable1Fitness, fitness_of, 3);
  EXPECT_GT(clamped, 100);
}

// A linear fitness selects along one direction every time: p_sigma grows
// until h_sigma = 0, so the stalled path and the (1 - h_sigma) c_1 c_c (2 - c_c)
// correction of (47) are checked too.
TEST(CmaEsUpdate, MatchesTheTutorialWhenHSigmaStalls) {
  Job job = cmaes_job();
  job.seed = 3;
  const Outcome outcome = run_and_compare(job, kTable1Fitness, linear_fitness, 12);
  EXPECT_GT(outcome.stalls, 0);
  EXPECT_LT(outcome.stalls, outcome.updates);
}

// An odd population: mu = floor(lambda / 2) = 7 and, by (49), the weights
// ln((lambda + 1) / 2) - ln i = ln 8 - ln i.
TEST(CmaEsUpdate, MatchesTheTutorialWithAnOddPopulation) {
  Job job = cmaes_job();
  job.cmaes.lambda = 15;
  auto fitness_of = [](int generation, const Proposal& p) {
    std::vector<double> fitness = kFixedFitness.at(generation - 1);
    fitness.push_back(-5.0 - generation);
    EXPECT_EQ(fitness.size(), p.population.size());
    return fitness;
  };
  run_and_compare(job, kTable1Fitness, fitness_of, 3);
}

// An IPOP restart (MODEL.md, "Restarts with a growing population") starts
// the tutorial's search afresh: from the best so far, with the initial
// sigma, C = I, empty paths, twice the population and the h_sigma
// correction counting its own updates from 1. A stall of one generation
// (every sample below Table 1's best) restarts at generation 2; the
// restart's updates are then compared with a fresh reference of lambda 28.
TEST(CmaEsUpdate, ARestartUpdatesAsAFreshSearchOfTheTutorial) {
  Job job = cmaes_job();
  job.seed = 3;
  job.cmaes.restarts = 1;
  job.cmaes.restart_stall = 1;
  std::unique_ptr<Optimizer> cma = make_optimizer(job);
  cma->ask();
  cma->tell(kTable1Fitness);
  cma->ask();
  cma->tell(std::vector<double>(14, 0.0));
  TutorialCmaEs ref(28, job.cmaes.sigma, to_vector(table1_chromosome(3)));  // 17.3, the best
  int stalls = 0;
  for (int g = 2; g <= 13; ++g) {
    const Proposal p = cma->ask();
    ASSERT_EQ(p.population.size(), 28u) << "generation " << g;
    const std::vector<double> fitness = linear_fitness(g, p);
    cma->tell(fitness);
    ref.update(p.population, fitness);
    EXPECT_GT(ref.h_sigma_margin, 1e-9) << "generation " << g;
    stalls += ref.h_sigma == 0;
    expect_state_of(*cma, ref, g);
  }
  EXPECT_GT(stalls, 0);
}

}  // namespace
}  // namespace deburr
