#include "mpi_link.hpp"

#include <mpi.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <thread>

namespace deburr::mpi {

namespace {

void check(int code, const char* call) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string(call) + " failed");
}

}  // namespace

bool launched() {
  // Open MPI's mpirun, PMIx launchers (srun --mpi=pmix) and PMI-2 (srun --mpi=pmi2).
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

void init(int& argc, char**& argv) {
  int provided = 0;
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  if (provided < MPI_THREAD_FUNNELED) {
    throw std::runtime_error("the MPI library does not support MPI_THREAD_FUNNELED");
  }
  // Errors come back as codes (and exceptions here), not as an abort inside MPI.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
}

void finalize() { MPI_Finalize(); }

void abort(int status) {
  MPI_Abort(MPI_COMM_WORLD, status);
  std::_Exit(status);  // MPI_Abort does not return; should it, the process still ends
}

int world_rank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

int world_size() {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

std::vector<char> gather(std::span<const char> mine) {
  const int size = static_cast<int>(mine.size());
  std::vector<char> all(world_rank() == 0 ? mine.size() * world_size() : 0);
  check(MPI_Gather(mine.data(), size, MPI_BYTE, all.data(), size, MPI_BYTE, 0, MPI_COMM_WORLD),
        "MPI_Gather");
  return all;
}

void send(int destination, Tag tag, std::span<const char> bytes) {
  check(MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, destination,
                 static_cast<int>(tag), MPI_COMM_WORLD),
        "MPI_Send");
}

struct PendingSends::Pending {
  std::vector<char> bytes;
  MPI_Request request = MPI_REQUEST_NULL;
};

PendingSends::PendingSends() = default;

PendingSends::~PendingSends() {
  progress();
  for (std::unique_ptr<Pending>& p : pending_) {
    MPI_Request_free(&p->request);
    static_cast<void>(p.release());  // MPI may still read the buffer
  }
}

void PendingSends::send(int destination, Tag tag, std::vector<char> bytes) {
  auto p = std::make_unique<Pending>(Pending{std::move(bytes), MPI_REQUEST_NULL});
  check(MPI_Isend(p->bytes.data(), static_cast<int>(p->bytes.size()), MPI_BYTE, destination,
                  static_cast<int>(tag), MPI_COMM_WORLD, &p->request),
        "MPI_Isend");
  pending_.push_back(std::move(p));
}

void PendingSends::progress() {
  std::erase_if(pending_, [](const std::unique_ptr<Pending>& p) {
    int done = 0;
    MPI_Test(&p->request, &done, MPI_STATUS_IGNORE);
    return done != 0;
  });
}

struct Inbox::Receiving {
  Message message;
  MPI_Request request = MPI_REQUEST_NULL;
  bool done = false;
};

Inbox::Inbox(std::optional<int> source) : source_(source) {}

Inbox::~Inbox() {
  for (std::unique_ptr<Receiving>& r : receiving_) {
    if (r->done) continue;
    MPI_Request_free(&r->request);
    static_cast<void>(r.release());  // MPI may still write into the buffer
  }
}

std::optional<Message> Inbox::poll() {
  for (;;) {  // match every message that has arrived, receiving into its own buffer
    int arrived = 0;
    MPI_Message matched;
    MPI_Status status;
    check(MPI_Improbe(source_.value_or(MPI_ANY_SOURCE), MPI_ANY_TAG, MPI_COMM_WORLD, &arrived,
                      &matched, &status),
          "MPI_Improbe");
    if (!arrived) break;
    int size = 0;
    MPI_Get_count(&status, MPI_BYTE, &size);
    auto r = std::make_unique<Receiving>();
    r->message = {status.MPI_SOURCE, static_cast<Tag>(status.MPI_TAG),
                  std::vector<char>(static_cast<std::size_t>(size))};
    check(MPI_Imrecv(r->message.bytes.data(), size, MPI_BYTE, &matched, &r->request), "MPI_Imrecv");
    receiving_.push_back(std::move(r));
  }
  for (std::size_t i = 0; i < receiving_.size(); ++i) {
    Receiving& r = *receiving_[i];
    if (!r.done) {
      int done = 0;
      check(MPI_Test(&r.request, &done, MPI_STATUS_IGNORE), "MPI_Test");
      r.done = done != 0;
    }
    const bool first_of_its_rank =
        std::none_of(receiving_.begin(), receiving_.begin() + static_cast<long>(i),
                     [&](const std::unique_ptr<Receiving>& earlier) {
                       return earlier->message.source == r.message.source;
                     });
    if (r.done && first_of_its_rank) {
      Message message = std::move(r.message);
      receiving_.erase(receiving_.begin() + static_cast<long>(i));
      return message;
    }
  }
  return std::nullopt;
}

void Backoff::wait() {
  std::this_thread::sleep_for(pause_);
  pause_ = std::min(pause_ * 2, kLongest);
}

}  // namespace deburr::mpi
