// The chromosome a command works on: the best of a stored run, or of one of
// its generations. InputError (a one-line message) when there is none yet.
#pragma once

#include "storage/run_store.hpp"

namespace deburr {

StoredIndividual best_of_run(RunStore& store, const RunInfo& run);

StoredIndividual best_of_generation(RunStore& store, const RunInfo& run, int gen);

}  // namespace deburr
