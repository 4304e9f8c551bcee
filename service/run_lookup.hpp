// What a command reads of a stored run: the job it was trained with, and the
// chromosome the command works on, the best of the run or of one of its
// generations. InputError (a one-line message) when there is none yet.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "optimizer/job.hpp"
#include "storage/run_store.hpp"

namespace deburr {

// The job a run was stored with, read back and validated; InputError, one
// line naming the run, when the stored text is not a valid job.
Job stored_job(const RunInfo& run);

// The job generation `gen` of a run of `job` was scored with: its epoch's
// training set under resample (epoch_job()), else the job itself.
Job generation_job(const Job& job, int gen);

// The run as each of its generations lists its cases: RunInfo::case_names
// are the run's, by case index, or under resample the generation's epoch's
// (generation_job()). The stored job is read, and each epoch's set drawn,
// once.
class RunByGeneration {
 public:
  // InputError for a resampling run whose stored job is not valid.
  explicit RunByGeneration(const RunInfo& run);

  const RunInfo& at(int gen);

 private:
  RunInfo run_;
  std::optional<Job> resampling_;  // the stored job, when it resamples
  std::map<int, RunInfo> epochs_;  // the run of each epoch after the first asked for
};

// Cases of a stored run: the training set of one of its generations, or a
// held-out set, and what they are.
struct RunCases {
  std::vector<CaseSpec> cases;
  // "the training set of generation 4 (epoch 2) of run 3 (main)", "the test
  // set of run 3 (main)"
  std::string description;
};

// The training cases generation `gen` of the run was scored on: its epoch's
// set under resample (generation_job()), else the job's. InputError for a
// generation the run did not store, as best_of_generation() says it, and for
// a stored job that is not valid.
RunCases training_cases_of(const RunInfo& run, int gen);

// The run's validation or test cases. InputError for a run whose job holds
// no such set, and for a stored job that is not valid.
RunCases held_out_cases_of(const RunInfo& run, HeldOutSet set);

StoredIndividual best_of_run(RunStore& store, const RunInfo& run);

StoredIndividual best_of_generation(RunStore& store, const RunInfo& run, int gen);

// Every individual of generation `gen`; InputError "run 3 has no generation
// 50 (41 stored)" for one not stored, as best_of_generation() says it.
std::vector<StoredIndividual> individuals_of_generation(RunStore& store, const RunInfo& run,
                                                        int gen);

}  // namespace deburr
