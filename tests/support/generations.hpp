// Made-up generations for storage tests: any size, any number of cases.
#pragma once

#include "storage/run_store.hpp"

namespace deburr::test {

// Generation `gen` of `population` individuals on `cases` cases, each
// individual's values its own (an elite carried from generation 0 on).
StoredGeneration synthetic_generation(int gen, int population, int cases = 1);

}  // namespace deburr::test
