// Which rules matter: the change of fitness when the genes of one rule, or of
// one whole table, move by ±shift table units (clamped to the gene bounds),
// all perturbed chromosomes evaluated as one parallel batch.
#pragma once

#include <vector>

#include "optimizer/population_evaluator.hpp"

namespace deburr {

struct RuleInfluence {
  int table = 0;
  int region = -1;           // -1: every rule of the table at once
  double up = 0;             // fitness change with the genes raised by shift
  double down = 0;           // ... lowered by shift
  double influence() const;  // the larger of |up| and |down|
};

struct InfluenceReport {
  double fitness = 0;                // of the unperturbed chromosome
  std::vector<RuleInfluence> rules;  // most influential first (ties: table order)
};

InfluenceReport rule_influence(const Problem& problem, PopulationEvaluator& evaluator,
                               const Genes& genes, double shift, double gene_min, double gene_max);

}  // namespace deburr
