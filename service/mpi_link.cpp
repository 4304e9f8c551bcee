#include "mpi_link.hpp"

#include <mpi.h>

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

std::string broadcast(const std::string& text) {
  long size = static_cast<long>(text.size());
  check(MPI_Bcast(&size, 1, MPI_LONG, 0, MPI_COMM_WORLD), "MPI_Bcast");
  std::string received =
      world_rank() == 0 ? text : std::string(static_cast<std::size_t>(size), ' ');
  check(MPI_Bcast(received.data(), static_cast<int>(size), MPI_BYTE, 0, MPI_COMM_WORLD),
        "MPI_Bcast");
  return received;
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
  for (const std::unique_ptr<Pending>& p : pending_) {
    // A send to a rank that is gone never completes: it is dropped, not waited for.
    MPI_Cancel(&p->request);
    MPI_Request_free(&p->request);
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

std::optional<Message> poll(std::optional<int> source) {
  int arrived = 0;
  MPI_Status status;
  check(MPI_Iprobe(source.value_or(MPI_ANY_SOURCE), MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status),
        "MPI_Iprobe");
  if (!arrived) return std::nullopt;
  int size = 0;
  MPI_Get_count(&status, MPI_BYTE, &size);
  Message message{status.MPI_SOURCE, static_cast<Tag>(status.MPI_TAG),
                  std::vector<char>(static_cast<std::size_t>(size))};
  check(MPI_Recv(message.bytes.data(), size, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG,
                 MPI_COMM_WORLD, MPI_STATUS_IGNORE),
        "MPI_Recv");
  return message;
}

void Backoff::wait() {
  std::this_thread::sleep_for(pause_);
  pause_ = std::min(pause_ * 2, kLongest);
}

}  // namespace deburr::mpi
