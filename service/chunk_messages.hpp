// The messages of an MPI evaluation: a job for the workers, a chunk of tasks
// (chromosome i on case c is task i * cases + c) with the chromosomes it
// needs, and the chunk's results. Every rank runs the same binary (checked at
// start-up), so results travel as their bytes.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/evaluation_result.hpp"
#include "core/rule_layout.hpp"

namespace deburr {

struct JobMessage {
  int threads = 0;       // per rank; 0: one per core of the rank
  std::string job_json;  // the job, as stored with a run
};

struct WorkChunk {
  std::uint64_t batch = 0;  // which evaluate() call it belongs to
  long first_task = 0;
  long count = 0;
  long first_individual = 0;  // chromosomes[0] is this individual of the batch
  std::vector<Genes> chromosomes;
};

struct ResultChunk {
  std::uint64_t batch = 0;
  long first_task = 0;
  bool cancelled = false;  // a stop signal cut it short: the results are incomplete
  std::vector<EvaluationResult> results;
};

std::vector<char> pack(const JobMessage& message);
std::vector<char> pack(const WorkChunk& chunk);
std::vector<char> pack(const ResultChunk& chunk);

// The message `bytes` hold; std::runtime_error if they are not one.
JobMessage unpack_job(std::span<const char> bytes);
WorkChunk unpack_work(std::span<const char> bytes);
ResultChunk unpack_result(std::span<const char> bytes);

}  // namespace deburr
