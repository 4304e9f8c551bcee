// The jobs a submission stands for (job_requests), as `deburr submit` and the
// HTTP API ask for them: --seeds, [sweep] tables and their refusals.
#include "service/batch_queue.hpp"

#include <gtest/gtest.h>

#include "core/input_error.hpp"

namespace deburr {
namespace {

const std::string kJob = "[stop]\nmax_generations = 1\n";

// The seeds of the jobs `seeds` makes of kJob.
std::vector<std::uint64_t> seeds_of(const std::string& seeds) {
  SubmitOverrides overrides;
  overrides.seeds = seeds;
  std::vector<std::uint64_t> out;
  for (const JobRequest& r : job_requests(kJob, "job.toml", {}, overrides, ProfileFiles::refused))
    out.push_back(r.job.seed);
  return out;
}

// The one-line error job_requests gives for `seeds`, or "" if it gives none.
std::string seeds_error(const std::string& seeds) {
  try {
    seeds_of(seeds);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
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

}  // namespace
}  // namespace deburr
