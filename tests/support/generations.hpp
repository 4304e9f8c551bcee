// Made-up generations for storage tests: any size, any number of cases.
#pragma once

#include "optimizer/generation_record.hpp"

namespace deburr::test {

// Generation `gen` of `population` individuals on `cases` cases, each
// individual's values its own (an elite carried from generation 0 on).
GenerationRecord synthetic_generation(int gen, int population, int cases = 1);

}  // namespace deburr::test
