// A worker rank's evaluation of the chunks rank 0 sends it: kLanes passes
// side by side per thread, in lanes that run on from one chunk into the
// next, each chunk a group of one TaskQueue (optimizer/task_queue.hpp) as it
// arrives. Evaluating chunk by chunk would empty every lane at the end of each
// chunk (passes differ in length, and the last of a chunk would run alone,
// at half a lane's speed), while rank 0 keeps the next chunk waiting in the
// inbox. Results go back chunk by chunk, in the order the chunks came, as
// soon as each is complete, without waiting for rank 0 to take them in: it
// looks only when one of its own lanes takes a task.
//
// A lane that finds no task left ends (evaluate_lanes() has no lane that
// waits); the stream ends with its last lane, and the next chunk starts a
// new one with every lane. Rank 0 keeps three chunks in flight per worker,
// which makes that the end of a generation, not a gap in the middle of one
// (measured: one stream a generation at populations 100 and 1000).
#pragma once

#include <atomic>
#include <optional>
#include <span>

#include "core/simulator.hpp"
#include "optimizer/population_evaluator.hpp"
#include "service/chunk_messages.hpp"
#include "service/mpi_link.hpp"

namespace deburr {

// Evaluates `first` and every chunk that arrives in `inbox` while lanes are
// busy, on one thread per workspace (the job's, kept from stream to stream;
// MPI is called from the first thread only), sending each chunk's results
// through `results`. Returns once no lane has a task left to take: with the
// message that arrived meanwhile and is not a chunk (the next job, or the
// stop), if there was one. A stop signal (`stop`) lets every lane finish its
// pass and take no other; the chunks left incomplete go back marked
// cancelled. std::runtime_error for a chunk that does not unpack.
std::optional<mpi::Message> evaluate_chunks(const Problem& problem, std::span<Workspace> workspaces,
                                            WorkChunk first, mpi::Inbox& inbox,
                                            mpi::PendingSends& results,
                                            const std::atomic<bool>& stop);

}  // namespace deburr
