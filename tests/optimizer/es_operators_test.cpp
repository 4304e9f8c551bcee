#include <gtest/gtest.h>

#include <set>

#include "optimizer/evolution_strategy.hpp"
#include "optimizer/random.hpp"

namespace deburr {
namespace {

TEST(Rng, StreamsArePerRunAndGeneration) {
  Rng a = Rng::for_generation(44, 3), b = Rng::for_generation(44, 3);
  Rng other_generation = Rng::for_generation(44, 4), other_seed = Rng::for_generation(45, 3);
  std::uint64_t first = a.next();
  EXPECT_EQ(first, b.next());
  EXPECT_NE(first, other_generation.next());
  EXPECT_NE(first, other_seed.next());
  for (int i = 0; i < 10000; ++i) {
    double u = a.u01();
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
    int k = a.below(7);
    EXPECT_GE(k, 0);
    EXPECT_LT(k, 7);
    double x = a.uniform(2, 5);
    EXPECT_GE(x, 2.0);
    EXPECT_LT(x, 5.0);
  }
}

TEST(Roulette, ProportionalToPositiveScoresOnly) {
  Rng rng = Rng::for_generation(1, 1);
  std::vector<double> fitness = {-5, 0, 3, -1, 1};
  std::vector<int> picks(5);
  for (int i = 0; i < 40000; ++i) ++picks[roulette(fitness, rng)];
  EXPECT_EQ(picks[0], 0);  // negative
  EXPECT_EQ(picks[1], 0);  // zero
  EXPECT_EQ(picks[3], 0);
  EXPECT_NEAR(picks[2] / 40000.0, 0.75, 0.01);
  EXPECT_NEAR(picks[4] / 40000.0, 0.25, 0.01);
}

TEST(Roulette, AllZeroOrNegativeIsUniformAndDrawsLikeUint) {
  for (std::vector<double> fitness : {std::vector<double>{0, 0, 0, 0}, {-1, -2, -3, -4}}) {
    Rng rng = Rng::for_generation(9, 2), same = Rng::for_generation(9, 2);
    std::vector<int> picks(4);
    for (int i = 0; i < 40000; ++i) {
      int pick = roulette(fitness, rng);
      EXPECT_EQ(pick, same.below(4));
      ++picks[pick];
    }
    for (int count : picks) EXPECT_NEAR(count / 40000.0, 0.25, 0.01);
  }
}

TEST(Roulette, DrawsOneU01AgainstTheTotal) {
  // u = U01 * total; the first running sum above u wins.
  std::vector<double> fitness = {1, 2, 3};
  Rng rng = Rng::for_generation(5, 5), copy = Rng::for_generation(5, 5);
  for (int i = 0; i < 1000; ++i) {
    double u = copy.u01() * 6;
    int expected = u < 1 ? 0 : (u < 3 ? 1 : 2);
    EXPECT_EQ(roulette(fitness, rng), expected);
  }
}

TEST(FloatingCrossover, EverySiteCopiesThePrefixAndBlendsTheRest) {
  Genes a{}, b{};
  for (int i = 0; i < kGeneCount; ++i) {
    a[i] = i;
    b[i] = 100 + i;
  }
  std::set<int> sites_seen;
  for (std::uint64_t g = 0; g < 3000 && sites_seen.size() < kGeneCount; ++g) {
    Rng rng = Rng::for_generation(11, g), copy = Rng::for_generation(11, g);
    const int site = copy.below(kGeneCount);
    sites_seen.insert(site);
    Genes c1, c2;
    floating_crossover(a, b, rng, c1, c2);
    for (int j = 0; j < kGeneCount; ++j) {
      if (j < site) {
        EXPECT_EQ(c1[j], a[j]);
        EXPECT_EQ(c2[j], b[j]);
        continue;
      }
      const double aj = copy.uniform(2, 5), bj = copy.uniform(2, 5);
      EXPECT_EQ(c1[j], a[j] + (b[j] - a[j]) / aj);
      EXPECT_EQ(c2[j], b[j] + (a[j] - b[j]) / bj);
      // Between 1/5 and 1/2 of the way towards the other parent.
      const double t1 = (c1[j] - a[j]) / (b[j] - a[j]);
      EXPECT_GT(t1, 0.2 - 1e-12);
      EXPECT_LE(t1, 0.5 + 1e-12);
    }
  }
  EXPECT_EQ(sites_seen.size(), static_cast<std::size_t>(kGeneCount));
}

TEST(Mutation, StaysWithinTheGeneBounds) {
  EsConfig config;
  config.mutation_probability = 1;  // every gene moves
  config.gene_min = -10;
  config.gene_max = 10;
  Rng rng = Rng::for_generation(3, 3);
  Genes genes;
  genes.fill(9.5);
  for (int round = 0; round < 200; ++round) {
    mutate(genes, config, rng);
    for (double g : genes) {
      EXPECT_GE(g, -10);
      EXPECT_LE(g, 10);
    }
  }
  // Out-of-bounds genes are clamped even when nothing mutates.
  config.mutation_probability = 0;
  genes.fill(50);
  mutate(genes, config, rng);
  for (double g : genes) EXPECT_EQ(g, 10);
}

TEST(Mutation, RateAndStep) {
  EsConfig config;  // 3% of genes, U(-3, 3)
  Rng rng = Rng::for_generation(8, 1);
  int changed = 0, total = 0;
  for (int round = 0; round < 3000; ++round) {
    Genes genes{};
    mutate(genes, config, rng);
    for (double g : genes) {
      ++total;
      if (g != 0) {
        ++changed;
        EXPECT_LE(std::abs(g), 3);
      }
    }
  }
  EXPECT_NEAR(static_cast<double>(changed) / total, 0.03, 0.003);
}

TEST(Elitism, BestFirstTiesToTheLowerIndex) {
  std::vector<double> fitness = {3, 7, 7, 1, 7};
  EXPECT_EQ(best_indices(fitness, 2), (std::vector<int>{1, 2}));
  EXPECT_EQ(best_indices(fitness, 4), (std::vector<int>{1, 2, 4, 0}));
}

TEST(EvolutionStrategy, PopulationsFromTableOne) {
  EsConfig small;
  small.population = 4;
  EvolutionStrategy es4(small, 1, table1_chromosomes());
  Proposal p4 = es4.ask();
  ASSERT_EQ(p4.population.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(p4.population[i], table1_chromosome(i));

  EsConfig large;
  large.population = 30;
  EvolutionStrategy es30(large, 1, table1_chromosomes());
  Proposal p30 = es30.ask();
  ASSERT_EQ(p30.population.size(), 30u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(p30.population[i], table1_chromosome(i));
  for (int i = 10; i < 30; ++i) {
    // Some Table-1 chromosome, every gene shifted by at most 3.
    bool near_one = false;
    for (int c = 0; c < kTable1Count && !near_one; ++c) {
      bool near = true;
      for (int g = 0; g < kGeneCount; ++g) {
        near = near && std::abs(p30.population[i][g] - table1_chromosome(c)[g]) <= 3;
      }
      near_one = near;
    }
    EXPECT_TRUE(near_one) << "individual " << i;
  }
  EXPECT_TRUE(
      std::all_of(p30.carried_from.begin(), p30.carried_from.end(), [](int c) { return c == -1; }));
}

TEST(EvolutionStrategy, ElitesAreCarriedAndTheRestAreNew) {
  EsConfig config;
  config.elite = 2;
  EvolutionStrategy es(config, 5, table1_chromosomes());
  Proposal first = es.ask();
  std::vector<double> fitness = {1, 9, 3, 9, 2, 0, 0, 0, 0, 5};
  es.tell(fitness);
  Proposal next = es.ask();
  EXPECT_EQ(next.generation, 1);
  ASSERT_EQ(next.population.size(), 10u);
  EXPECT_EQ(next.carried_from[0], 1);
  EXPECT_EQ(next.carried_from[1], 3);
  EXPECT_EQ(next.population[0], first.population[1]);
  EXPECT_EQ(next.population[1], first.population[3]);
  for (int i = 2; i < 10; ++i) EXPECT_EQ(next.carried_from[i], -1);
}

TEST(EvolutionStrategy, RestoreContinuesExactly) {
  EsConfig config;
  EvolutionStrategy a(config, 21, table1_chromosomes()), b(config, 21, table1_chromosomes());
  Proposal p0 = a.ask();
  std::vector<double> fitness(10);
  for (int i = 0; i < 10; ++i) fitness[i] = (i * 7) % 10;
  a.tell(fitness);
  b.restore(0, p0.population, fitness, a.save_state());
  EXPECT_EQ(a.ask().population, b.ask().population);
}

}  // namespace
}  // namespace deburr
