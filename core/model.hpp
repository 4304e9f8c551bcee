// Model: the immutable, validated description of a deburring problem, built
// once and shared read-only by any number of concurrent evaluations.
#pragma once

#include "burr_case.hpp"
#include "rule_base.hpp"
#include "settings.hpp"

namespace deburr {

class Model {
 public:
  // Validates `settings` (throws InputError) and derives the grid and rules.
  explicit Model(const Settings& settings);

  const Settings& settings() const { return settings_; }
  const Grid& grid() const { return grid_; }
  const RuleBase& rules() const { return rules_; }
  int steps_per_control() const { return steps_per_control_; }

 private:
  Settings settings_;
  Grid grid_;
  RuleBase rules_;
  int steps_per_control_;
};

}  // namespace deburr
