#include "rule_layout.hpp"

#include <stdexcept>

namespace deburr {

namespace {

constexpr std::array<RuleTableLayout, kTableCount> kTables = {{
    {"M1", RuleInput::e1, "kg", 0, 6, {-5e-4, 0.0, 1e-3, 2e-3, 3e-3}},
    {"M2", RuleInput::v2, "kg", 6, 3, {1e-2, 3e-2}},
    {"B1", RuleInput::e1, "N s/m", 9, 6, {-1e-3, -5e-4, 0.0, 8e-4, 1.5e-3}},
    {"B2", RuleInput::v2, "N s/m", 15, 3, {0.0, 2e-2}},
    {"K1", RuleInput::e1, "N/m", 18, 6, {-1e-3, 0.0, 1e-4, 3e-3, 5e-3}},
    {"K2", RuleInput::v2, "N/m", 24, 3, {1.5e-2, 2.5e-2}},
    {"X1d", RuleInput::e1, "m", 27, 4, {-5e-4, -1e-4, 0.0}},
    {"X2d", RuleInput::e2, "m", 31, 3, {1e-2, 3e-2}},
}};

// Table 1 by rule (row) and chromosome (column); rows in gene order.
constexpr double kTable1[kGeneCount][kTable1Count] = {
    // M1
    {-2, -2, -3, -3, -3, -2, -2, -2, -5, -5},
    {-1, -1, -1, -2, -2, -2, -2, -2, -2, -2},
    {1, 1, 1, 1, 1, 1, 1, 1, 1, 1},
    {10, 8, 7, 9, 9, 8, 8, 6, 6, 6},
    {20, 12, 15, 11, 11, 15, 15, 14, 14, 12},
    {20, 13, 20, 16, 16, 18, 18, 20, 20, 15},
    // M2
    {-3, -1, -2, -3, -2, -2, -2, -2, -3, -3},
    {5, 3, 3, 5, 5, 4, 3, 3, 5, 5},
    {10, 8, 7, 7, 6, 6, 5, 10, 7, 7},
    // B1
    {-8, -6, -5, -5, -5, -5, -10, -10, -10, -8},
    {-5, -4, -3, -4, -4, -4, -4, -4, -4, -5},
    {-2, -1, -1, -2, -2, -2, -1, -1, -1, -2},
    {1, 1, 1, 1, 1, 1, 1, 1, 1, 1},
    {2, 2, 2, 3, 3, 2, 2, 2, 2, 2},
    {13, 10, 10, 9, 9, 8, 5, 5, 6, 8},
    // B2
    {-1, -1, -2, -2, -2, -2, -1, -2, -3, -1},
    {5, 3, 3, 3, 4, 4, 5, 5, 7, 5},
    {20, 12, 15, 15, 12, 12, 15, 18, 11, 20},
    // K1
    {-5, -5, -5, -5, -4, -4, -5, -5, -5, -5},
    {-4, -4, -4, -4, -3, -3, -4, -4, -4, -4},
    {1, 1, 1, 1, 1, 1, 1, 1, 1, 1},
    {5, 3, 3, 3, 3, 3, 5, 3, 3, 2},
    {10, 8, 8, 8, 7, 9, 10, 7, 7, 6},
    {12, 10, 10, 10, 9, 9, 13, 9, 9, 8},
    // K2
    {-1, -2, -3, -4, -1, -1, -1, -1, -3, -3},
    {20, 15, 12, 10, 8, 6, 16, 18, 18, 15},
    {30, 25, 20, 15, 10, 12, 22, 20, 20, 30},
    // X1d
    {-5, -5, -3, -4, -4, -2, -2, -2, -2, -2},
    {-3, -3, -2, -2, -2, -2, -1, -1, -1, -1},
    {-1, -1, -1, -1, -1, -1, -1, -1, -1, -1},
    {0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    // X2d
    {2, 2, 2, 2, 2, 2, 2, 2, 2, 2},
    {0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {-5, -4, -6, -6, -6, -5, -5, -5, -5, -5},
};

constexpr std::array<Genes, kTable1Count> transpose_table1() {
  std::array<Genes, kTable1Count> chromosomes{};
  for (int gene = 0; gene < kGeneCount; ++gene) {
    for (int c = 0; c < kTable1Count; ++c) chromosomes[c][gene] = kTable1[gene][c];
  }
  return chromosomes;
}

constexpr std::array<Genes, kTable1Count> kTable1Chromosomes = transpose_table1();

}  // namespace

std::span<const RuleTableLayout, kTableCount> rule_tables() { return kTables; }

const Genes& table1_chromosome(int index) {
  if (index < 0 || index >= kTable1Count) throw std::out_of_range("Table 1 has chromosomes 1..10");
  return kTable1Chromosomes[index];
}

std::vector<Genes> table1_chromosomes() {
  return {kTable1Chromosomes.begin(), kTable1Chromosomes.end()};
}

}  // namespace deburr
