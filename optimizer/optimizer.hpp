// Optimizer: a search strategy behind a small ask/tell interface. The driver
// asks for a population, evaluates it, tells the fitness back, and stores
// what save_state() returns, so a run can stop after any generation and be
// continued with restore().
#pragma once

#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "core/rule_layout.hpp"

namespace deburr {

struct Proposal {
  int generation = 0;
  std::vector<Genes> population;
  // carried_from[i] >= 0: individual i is unchanged from that individual of
  // the previous generation, whose results it keeps; -1: evaluate it.
  std::vector<int> carried_from;
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;

  // The next generation's population.
  virtual Proposal ask() = 0;

  // The fitness of every individual of the last proposal, by index.
  virtual void tell(std::span<const double> fitness) = 0;

  // What the optimizer needs, besides the last generation's population and
  // fitness, to continue after the last tell(); stored with each generation.
  virtual nlohmann::json save_state() const = 0;

  // Continues as if `population` with `fitness` had just been told for
  // generation `generation`, with `state` from save_state() at that point.
  virtual void restore(int generation, std::span<const Genes> population,
                       std::span<const double> fitness, const nlohmann::json& state) = 0;
};

}  // namespace deburr
