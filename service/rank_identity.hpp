// What makes the ranks of an MPI job interchangeable: results are
// bit-identical across ranks only if every rank runs the same binary with the
// same libm, on processors that lead that libm down the same code paths, and
// the same command. Each rank describes itself; rank 0 compares.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "service/process_identity.hpp"

namespace deburr {

// Fixed-size and trivially copyable: it travels between ranks as bytes.
struct RankIdentity {
  char version[32] = {};     // the program's version
  std::uint64_t binary = 0;  // FNV-1a hash of the running executable's bytes
  std::uint64_t libm = 0;    // ... of the libm it loaded
  // The processor features glibc's libm picks its code paths by: bits FMA,
  // AVX2, AVX, FMA4.
  std::uint32_t libm_path = 0;
  std::uint64_t command = 0;  // ... of its arguments after the program name
  char host[64] = {};         // where it runs, for liveness checks and messages
  char boot[40] = {};
  std::int64_t pid = 0;
  std::uint64_t start = 0;  // the process's start time (see ProcessIdentity)
  std::int32_t cores = 0;   // threads it runs for threads = 0: its OpenMP default
};

// This process, started with `argc`/`argv`.
RankIdentity this_rank(int argc, char** argv);

// The process `identity` names, for a liveness check.
ProcessIdentity rank_owner(const RankIdentity& identity);

// Why rank `rank` cannot join rank 0 (`root`), in one line; nothing if it can.
std::optional<std::string> rank_mismatch(const RankIdentity& root, const RankIdentity& other,
                                         int rank);

}  // namespace deburr
