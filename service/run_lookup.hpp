// What a command reads of a stored run: the job it was trained with, and the
// chromosome the command works on, the best of the run or of one of its
// generations. InputError (a one-line message) when there is none yet.
#pragma once

#include "optimizer/job.hpp"
#include "storage/run_store.hpp"

namespace deburr {

// The job a run was stored with, read back and validated; InputError, one
// line naming the run, when the stored text is not a valid job.
Job stored_job(const RunInfo& run);

StoredIndividual best_of_run(RunStore& store, const RunInfo& run);

StoredIndividual best_of_generation(RunStore& store, const RunInfo& run, int gen);

// Every individual of generation `gen`; InputError "run 3 has no generation
// 50 (41 stored)" for one not stored, as best_of_generation() says it.
std::vector<StoredIndividual> individuals_of_generation(RunStore& store, const RunInfo& run,
                                                        int gen);

}  // namespace deburr
