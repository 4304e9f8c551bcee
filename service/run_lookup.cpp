#include "run_lookup.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>

#include "core/input_error.hpp"

namespace deburr {

bool owner_alive(const RunInfo& run) {
  if (run.owner) return run_owner_alive(*run.owner);
  // A file of schema < 4 names the owner by its PID only.
  // A reused PID may be this very process.
  if (!run.pid || *run.pid <= 0 || *run.pid == getpid()) return false;
  return kill(static_cast<pid_t>(*run.pid), 0) == 0 || errno == EPERM;
}

StoredIndividual best_of_run(RunStore& store, const RunInfo& run) {
  std::optional<StoredIndividual> best =
      store.best_individual(run.id, static_cast<int>(run.case_names.size()));
  if (!best) throw InputError(fmt::format("run {} has no stored generation yet", run.id));
  return *best;
}

StoredIndividual best_of_generation(RunStore& store, const RunInfo& run, int gen) {
  std::optional<StoredIndividual> best =
      store.best_of_generation(run.id, gen, static_cast<int>(run.case_names.size()));
  if (!best) {
    throw InputError(
        fmt::format("run {} has no generation {} ({} stored)", run.id, gen, run.generations));
  }
  return *best;
}

}  // namespace deburr
