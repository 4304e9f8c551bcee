// The parts of the MPI backend that need no MPI world: the messages between
// ranks, and what a rank's identity compares.
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>

#include "core/simulator.hpp"
#include "optimizer/job.hpp"
#include "service/chunk_messages.hpp"
#include "service/rank_identity.hpp"

namespace deburr {
namespace {

TEST(ChunkMessages, ARoundTripKeepsEveryBit) {
  const Job job;
  const Problem problem = make_problem(job);
  const std::vector<Genes> table1 = table1_chromosomes();
  Workspace workspace;
  ResultChunk results{7, 3, true, {}};
  for (int i = 0; i < 3; ++i)
    results.results.push_back(evaluate(problem.model, table1[i], problem.cases[0], workspace));
  const ResultChunk back = unpack_result(pack(results));
  EXPECT_EQ(back.batch, 7u);
  EXPECT_EQ(back.first_task, 3);
  EXPECT_TRUE(back.cancelled);
  ASSERT_EQ(back.results.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(std::memcmp(&back.results[i], &results.results[i], sizeof(EvaluationResult)), 0);
  }

  const WorkChunk work{9, 4, 5, 2, {table1[2], table1[3], table1[4]}};
  const WorkChunk work_back = unpack_work(pack(work));
  EXPECT_EQ(work_back.batch, 9u);
  EXPECT_EQ(work_back.first_task, 4);
  EXPECT_EQ(work_back.count, 5);
  EXPECT_EQ(work_back.first_individual, 2);
  EXPECT_EQ(work_back.chromosomes, work.chromosomes);

  const JobMessage job_back = unpack_job(pack(JobMessage{2, job_to_json(job).dump()}));
  EXPECT_EQ(job_back.threads, 2);
  EXPECT_EQ(job_from_json(nlohmann::json::parse(job_back.job_json)).seed, job.seed);
}

TEST(ChunkMessages, TruncatedOrOversizedBytesAreRefused) {
  std::vector<char> bytes = pack(WorkChunk{1, 0, 2, 0, {Genes{}, Genes{}}});
  std::vector<char> longer = bytes;
  longer.push_back(0);
  bytes.pop_back();
  EXPECT_THROW(unpack_work(bytes), std::runtime_error);
  EXPECT_THROW(unpack_work(longer), std::runtime_error);
  EXPECT_THROW(unpack_result(std::vector<char>(5)), std::runtime_error);
}

TEST(RankIdentity, SameProgramAndCommandJoinsAnyDifferenceIsNamed) {
  char arg0[] = "deburr", arg1[] = "train", arg2[] = "--seed", arg3[] = "2";
  char* argv[] = {arg0, arg1, arg2, arg3};
  const RankIdentity root = this_rank(4, argv);
  EXPECT_NE(root.binary, 0u);
  EXPECT_NE(root.libm, 0u);
  EXPECT_GT(root.cores, 0);
  EXPECT_EQ(rank_owner(root), this_process());
  EXPECT_FALSE(rank_mismatch(root, this_rank(4, argv), 1));

  RankIdentity other = root;
  other.binary ^= 1;
  EXPECT_NE(rank_mismatch(root, other, 2)->find("rank 2 (on "), std::string::npos);
  EXPECT_NE(rank_mismatch(root, other, 2)->find("runs another deburr binary than rank 0"),
            std::string::npos);
  other = root;
  std::strcpy(other.version, "0.0.9");
  EXPECT_NE(rank_mismatch(root, other, 1)->find("(deburr 0.0.9, "), std::string::npos);
  other = root;
  other.libm ^= 1;
  EXPECT_NE(rank_mismatch(root, other, 1)->find("loads another libm than rank 0"),
            std::string::npos);
  other = root;
  other.libm_path ^= 1;
  EXPECT_NE(rank_mismatch(root, other, 1)->find("leads libm down other code paths"),
            std::string::npos);
  EXPECT_NE(rank_mismatch(root, this_rank(3, argv), 1)->find("other arguments"), std::string::npos);
}

}  // namespace
}  // namespace deburr
