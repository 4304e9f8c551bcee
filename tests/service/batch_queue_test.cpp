// The jobs a submission stands for (job_requests), as `deburr submit` and the
// HTTP API ask for them: --seeds, [sweep] tables and their refusals.
#include "service/batch_queue.hpp"

#include <gtest/gtest.h>

#include "core/input_error.hpp"
#include "support/error_message.hpp"

namespace deburr {
namespace {

const std::string kJob = "[stop]\nmax_generations = 1\n";

// The requests of the job file `text` with `overrides`.
std::vector<JobRequest> requests(const std::string& text, const SubmitOverrides& overrides = {}) {
  return job_requests(text, "job.toml", {}, overrides, ProfileFiles::refused);
}

// The seeds of the jobs `seeds` makes of kJob.
std::vector<std::uint64_t> seeds_of(const std::string& seeds) {
  SubmitOverrides overrides;
  overrides.seeds = seeds;
  std::vector<std::uint64_t> out;
  for (const JobRequest& r : requests(kJob, overrides)) out.push_back(r.job.seed);
  return out;
}

// The error job_requests gives for `text` with `overrides`, or "" if none.
std::string request_error(const std::string& text, const SubmitOverrides& overrides = {}) {
  return test::message_of<InputError>([&] { requests(text, overrides); });
}

std::string seeds_error(const std::string& seeds) {
  SubmitOverrides overrides;
  overrides.seeds = seeds;
  return request_error(kJob, overrides);
}

TEST(JobRequests, SeedsNameRangesAndSingleSeedsInOrder) {
  EXPECT_EQ(seeds_of("3"), (std::vector<std::uint64_t>{3}));
  EXPECT_EQ(seeds_of("1,4,9-12"), (std::vector<std::uint64_t>{1, 4, 9, 10, 11, 12}));
  EXPECT_EQ(seeds_of("0-1"), (std::vector<std::uint64_t>{0, 1}));
}

// A range up to the largest 64-bit number once wrapped the seed loop around,
// and filled memory until the allocation failed; seeds stop at 2^53 - 1, as
// `train --seed` does.
TEST(JobRequests, SeedsAbove2To53Minus1AreRefusedAndTheLargestIsTaken) {
  EXPECT_EQ(seeds_of("9007199254740990-9007199254740991"),
            (std::vector<std::uint64_t>{9007199254740990, 9007199254740991}));
  for (const std::string seeds :
       {"18446744073709551615", "18446744073709551614-18446744073709551615", "9007199254740992",
        "1-9007199254740992", "99999999999999999999999"}) {
    EXPECT_NE(seeds_error(seeds).find("is out of range: use 0 to 9007199254740991"),
              std::string::npos)
        << seeds << ": " << seeds_error(seeds);
  }
}

TEST(JobRequests, OneSubmissionQueuesAtMostTenThousandJobs) {
  EXPECT_EQ(seeds_of("1-10000").size(), 10000u);
  EXPECT_NE(seeds_error("1-10001").find("names more than 10000 seeds"), std::string::npos);
  EXPECT_NE(seeds_error("1-5000,6001-11001").find("names more than 10000 seeds"),
            std::string::npos);
  EXPECT_NE(seeds_error("0-9007199254740991").find("names more than 10000 seeds"),
            std::string::npos);
}

// --seeds 1-3,2,2 queued seed 2 three times, three jobs of one result.
TEST(JobRequests, ASeedNamedTwiceIsRefused) {
  EXPECT_EQ(seeds_error("1-3,2,2"),
            "--seeds '1-3,2,2' names seed 2 more than once: each seed is one job, name it once");
  EXPECT_NE(seeds_error("7,7").find("names seed 7 more than once"), std::string::npos);
  EXPECT_NE(seeds_error("1-5,5-9").find("names seed 5 more than once"), std::string::npos);
}

// A [sweep] over seed beside --seeds queued jobs named "default [seed=1
// seed=5]" and "default [seed=2 seed=5]": --seeds replaced the swept seed.
TEST(JobRequests, ASweepOfSeedsBesideSeedsIsRefused) {
  SubmitOverrides overrides;
  overrides.seeds = "5";
  EXPECT_EQ(request_error(kJob + "[sweep]\nseed = [1, 2]\n", overrides),
            "job.toml: its [sweep] lists seed and --seeds sets it too: set it in one place");
  EXPECT_EQ(requests(kJob + "[sweep]\nseed = [1, 2]\n").size(), 2u);
}

// A sweep over a whole table replaced it: `stop = [{target_score = 1}]`
// queued max_generations 100 beside the file's [stop] max_generations = 1.
TEST(JobRequests, ASweepOfTablesOrListsIsRefusedNamingTheKey) {
  EXPECT_EQ(request_error(kJob + "[sweep]\nstop = [{target_score = 1}]\n"),
            "job.toml: sweep.stop holds a table: a sweep lists single values of one key, e.g. "
            "\"stop.max_generations\" = [50, 100]");
  EXPECT_NE(
      request_error(kJob + "[sweep]\nes = [{population = 5}]\n").find("sweep.es holds a table"),
      std::string::npos);
  EXPECT_NE(request_error(kJob + "[sweep]\ncases = [[\"case1\"], [\"case2\"]]\n")
                .find("sweep.cases holds a list"),
            std::string::npos);
  EXPECT_NE(request_error(kJob + "[sweep]\nseed = [1, [2]]\n").find("sweep.seed holds a list"),
            std::string::npos);
  EXPECT_EQ(requests(kJob + "[sweep]\n\"stop.max_generations\" = [1, 2]\n").size(), 2u);
}

// Jobs that differ only where the job does not look train alike: one of
// them is refused, naming both.
TEST(JobRequests, JobsThatWouldTrainAlikeAreRefused) {
  EXPECT_EQ(request_error(kJob + "[sweep]\noptimizer = [\"es\", \"cmaes\"]\n"
                                 "\"es.population\" = [10, 30]\n"),
            "job.toml: jobs 'default [es.population=10 optimizer=cmaes]' and 'default "
            "[es.population=30 optimizer=cmaes]' would train alike: sweep only values that change "
            "the job (CMA-ES uses no es.* key, the ES no cmaes.* key)");
  EXPECT_NE(
      request_error(kJob + "[sweep]\n\"cmaes.population\" = [8, 12]\n").find("would train alike"),
      std::string::npos);
  EXPECT_NE(request_error(kJob + "[sweep]\nseed = [3, 3]\n").find("would train alike"),
            std::string::npos);
  SubmitOverrides kb;
  kb.assignments = {"kb=3e-4"};
  EXPECT_NE(request_error(kJob + "[sweep]\n\"settings.kb\" = [1e-4, 2e-4]\n", kb)
                .find("would train alike"),
            std::string::npos);
  // What does change the job is queued: both optimizers, the ES's sizes.
  EXPECT_EQ(requests(kJob + "[sweep]\noptimizer = [\"es\", \"cmaes\"]\n"
                            "\"settings.kb\" = [1e-4, 2e-4]\n")
                .size(),
            4u);
  EXPECT_EQ(requests(kJob + "[sweep]\n\"es.population\" = [10, 30]\n").size(), 2u);
}

// The optimizer could only be set in a job file: --optimizer sets every
// job's, and refuses a sweep over it, whose values it would override.
TEST(JobRequests, AnOptimizerGivenSetsEveryJobsAndRefusesASweepOverIt) {
  SubmitOverrides overrides;
  overrides.optimizer = OptimizerKind::cmaes;
  const std::vector<JobRequest> jobs =
      requests(kJob + "[sweep]\n\"settings.kb\" = [1e-4, 2e-4]\n", overrides);
  ASSERT_EQ(jobs.size(), 2u);
  for (const JobRequest& job : jobs) {
    EXPECT_EQ(job.job.optimizer, OptimizerKind::cmaes);
    EXPECT_NE(job.job_as_given.find("# overrides: --optimizer cmaes"), std::string::npos);
  }
  EXPECT_EQ(request_error(kJob + "[sweep]\noptimizer = [\"es\", \"cmaes\"]\n", overrides),
            "job.toml: its [sweep] lists optimizer and --optimizer sets it too: set it in one "
            "place");
}

}  // namespace
}  // namespace deburr
