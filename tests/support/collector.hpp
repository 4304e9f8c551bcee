// A training observer that keeps every generation it is handed.
#pragma once

#include <vector>

#include "optimizer/generation_record.hpp"

namespace deburr::test {

struct Collector : GenerationObserver {
  std::vector<GenerationRecord> records;
  void on_generation(const GenerationRecord& r) override { records.push_back(r); }
};

}  // namespace deburr::test
