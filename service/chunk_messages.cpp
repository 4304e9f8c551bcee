#include "chunk_messages.hpp"

#include <cstring>
#include <stdexcept>
#include <type_traits>

namespace deburr {

namespace {

static_assert(std::is_trivially_copyable_v<EvaluationResult>);
static_assert(std::is_trivially_copyable_v<Genes>);

struct WorkHeader {
  std::uint64_t batch;
  std::int64_t first_task, count, first_individual, chromosomes;
};

struct ResultHeader {
  std::uint64_t batch;
  std::int64_t first_task, count, cancelled;
};

template <class T>
void append(std::vector<char>& bytes, const T* values, std::size_t n) {
  if (n == 0) return;
  const std::size_t at = bytes.size();
  bytes.resize(at + n * sizeof(T));
  std::memcpy(bytes.data() + at, values, n * sizeof(T));
}

// Reads `n` values of T at `offset`, advancing it; throws past the end.
template <class T>
void take(std::span<const char> bytes, std::size_t& offset, T* values, std::size_t n) {
  const std::size_t size = n * sizeof(T);
  if (offset + size > bytes.size()) throw std::runtime_error("a truncated MPI message");
  if (size == 0) return;
  std::memcpy(static_cast<void*>(values), bytes.data() + offset, size);
  offset += size;
}

void expect_end(std::span<const char> bytes, std::size_t offset) {
  if (offset != bytes.size()) throw std::runtime_error("an MPI message of the wrong size");
}

}  // namespace

std::vector<char> pack(const JobMessage& message) {
  std::vector<char> bytes;
  const std::int64_t threads = message.threads;
  append(bytes, &threads, 1);
  append(bytes, message.job_json.data(), message.job_json.size());
  return bytes;
}

std::vector<char> pack(const WorkChunk& chunk) {
  const WorkHeader header{chunk.batch, chunk.first_task, chunk.count, chunk.first_individual,
                          static_cast<std::int64_t>(chunk.chromosomes.size())};
  std::vector<char> bytes;
  append(bytes, &header, 1);
  append(bytes, chunk.chromosomes.data(), chunk.chromosomes.size());
  return bytes;
}

std::vector<char> pack(const ResultChunk& chunk) {
  const ResultHeader header{chunk.batch, chunk.first_task,
                            static_cast<std::int64_t>(chunk.results.size()), chunk.cancelled};
  std::vector<char> bytes;
  append(bytes, &header, 1);
  append(bytes, chunk.results.data(), chunk.results.size());
  return bytes;
}

JobMessage unpack_job(std::span<const char> bytes) {
  std::size_t offset = 0;
  std::int64_t threads = 0;
  take(bytes, offset, &threads, 1);
  return {static_cast<int>(threads), std::string(bytes.begin() + offset, bytes.end())};
}

WorkChunk unpack_work(std::span<const char> bytes) {
  std::size_t offset = 0;
  WorkHeader header{};
  take(bytes, offset, &header, 1);
  WorkChunk chunk{header.batch, header.first_task, header.count, header.first_individual, {}};
  if (header.chromosomes < 0 || header.count < 0) throw std::runtime_error("a bad MPI message");
  chunk.chromosomes.resize(static_cast<std::size_t>(header.chromosomes));
  take(bytes, offset, chunk.chromosomes.data(), chunk.chromosomes.size());
  expect_end(bytes, offset);
  return chunk;
}

ResultChunk unpack_result(std::span<const char> bytes) {
  std::size_t offset = 0;
  ResultHeader header{};
  take(bytes, offset, &header, 1);
  if (header.count < 0) throw std::runtime_error("a bad MPI message");
  ResultChunk chunk{header.batch, header.first_task, header.cancelled != 0, {}};
  chunk.results.resize(static_cast<std::size_t>(header.count));
  take(bytes, offset, chunk.results.data(), chunk.results.size());
  expect_end(bytes, offset);
  return chunk;
}

}  // namespace deburr
