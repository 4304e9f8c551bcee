// The chromosomes a real generation evaluates, shared by the benchmarks that
// time one: generation 1 of the paper's ES at a population (its children;
// the elite is carried).
#pragma once

#include <vector>

#include "optimizer/population_evaluator.hpp"

namespace deburr {

std::vector<Genes> generation_one(const Problem& problem, int population);

}  // namespace deburr
