/// \file comm_mpi.cpp
/// The communicator over MPI (Open MPI): collectives with byte counts checked against MPI's int limits.

#include "engine/comm_mpi.hpp"

#include <climits>
#include <cstdlib>
#include <cstdio>
#include <stdexcept>

namespace swsph::engine {

namespace {
void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) {
    char msg[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(rc, msg, &len);
    throw std::runtime_error(std::string("MPI: ") + what + " failed: " + std::string(msg, static_cast<std::size_t>(len)));
  }
}
int as_count(std::size_t n, const char* what) {
  if (n > static_cast<std::size_t>(INT_MAX))
    throw std::runtime_error(std::string("MPI: ") + what + ": " + std::to_string(n) +
                             " bytes in one message, more than MPI's int count allows");
  return static_cast<int>(n);
}
}  // namespace

bool mpi_built() { return true; }

std::string mpi_library_version() {
  char v[MPI_MAX_LIBRARY_VERSION_STRING];
  int len = 0;
  MPI_Get_library_version(v, &len);
  std::string s(v, static_cast<std::size_t>(len));
  if (auto nl = s.find_first_of("\r\n"); nl != std::string::npos) s.resize(nl);
  if (auto comma = s.find(','); comma != std::string::npos) s.resize(comma);  // "Open MPI v4.1.4"
  return s;
}

mpi_communicator::mpi_communicator(int& argc, char**& argv) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = 0;
    check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    owns_init_ = true;
    if (provided < MPI_THREAD_FUNNELED)
      throw std::runtime_error("MPI: the library does not provide MPI_THREAD_FUNNELED (threads inside a rank)");
  }
  check(MPI_Comm_dup(MPI_COMM_WORLD, &comm_), "MPI_Comm_dup");
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
}

mpi_communicator::~mpi_communicator() {
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (finalised) return;
  if (comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
  if (owns_init_) MPI_Finalize();
}

std::string mpi_communicator::describe() const {
  return mpi_library_version() + ", " + std::to_string(size_) + (size_ == 1 ? " rank" : " ranks");
}

std::vector<double> mpi_communicator::all_gather(double v) {
  std::vector<double> out(static_cast<std::size_t>(size_));
  check(MPI_Allgather(&v, 1, MPI_DOUBLE, out.data(), 1, MPI_DOUBLE, comm_), "MPI_Allgather");
  return out;
}

std::vector<std::uint64_t> mpi_communicator::all_gather(std::uint64_t v) {
  std::vector<std::uint64_t> out(static_cast<std::size_t>(size_));
  check(MPI_Allgather(&v, 1, MPI_UINT64_T, out.data(), 1, MPI_UINT64_T, comm_), "MPI_Allgather");
  return out;
}

std::vector<std::string> mpi_communicator::all_gather_bytes(std::string_view bytes) {
  const auto n = static_cast<std::size_t>(size_);
  const auto sizes = all_gather(static_cast<std::uint64_t>(bytes.size()));
  std::vector<int> counts(n), displs(n);
  std::size_t total = 0;
  for (std::size_t r = 0; r < n; ++r) {
    counts[r] = as_count(sizes[r], "MPI_Allgatherv");
    displs[r] = as_count(total, "MPI_Allgatherv");
    total += sizes[r];
  }
  std::string all(total, '\0');
  check(MPI_Allgatherv(bytes.data(), as_count(bytes.size(), "MPI_Allgatherv"), MPI_BYTE, all.data(), counts.data(),
                       displs.data(), MPI_BYTE, comm_),
        "MPI_Allgatherv");
  std::vector<std::string> out(n);
  for (std::size_t r = 0; r < n; ++r) out[r] = all.substr(static_cast<std::size_t>(displs[r]), sizes[r]);
  return out;
}

std::vector<std::string> mpi_communicator::exchange(const std::vector<std::string>& send) {
  const auto n = static_cast<std::size_t>(size_);
  if (send.size() != n) throw std::logic_error("communicator::exchange: one buffer per rank expected");
  std::vector<int> scount(n), rcount(n);
  for (std::size_t r = 0; r < n; ++r) scount[r] = as_count(send[r].size(), "MPI_Isend");
  check(MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, comm_), "MPI_Alltoall");
  // Each buffer straight from send[r] into out[r], point to point (no packed send buffer, no copies out of a
  // packed receive buffer: for the output's gather of every row these copies and their page faults took most
  // of the exchange). Messages between two ranks do not overtake each other, so one tag serves every call.
  constexpr int tag = 16;
  std::vector<std::string> out(n);
  std::vector<MPI_Request> req;
  req.reserve(2 * n);
  const auto self = static_cast<std::size_t>(rank_);
  for (std::size_t r = 0; r < n; ++r) {
    if (r == self || rcount[r] == 0) continue;
    out[r].resize(static_cast<std::size_t>(rcount[r]));
    req.emplace_back();
    check(MPI_Irecv(out[r].data(), rcount[r], MPI_BYTE, static_cast<int>(r), tag, comm_, &req.back()), "MPI_Irecv");
  }
  for (std::size_t r = 0; r < n; ++r) {
    if (r == self || scount[r] == 0) continue;
    req.emplace_back();
    check(MPI_Isend(send[r].data(), scount[r], MPI_BYTE, static_cast<int>(r), tag, comm_, &req.back()), "MPI_Isend");
  }
  if (!req.empty())
    check(MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
  out[self] = send[self];
  return out;
}

void mpi_communicator::barrier() { check(MPI_Barrier(comm_), "MPI_Barrier"); }

void mpi_communicator::abort(int status, const std::string& why) {
  std::fprintf(stderr, "rank %d of %d: %s\n", rank_, size_, why.c_str());
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, status);
  std::_Exit(status);  // MPI_Abort does not return; this keeps [[noreturn]] true if it ever did
}

std::unique_ptr<communicator> make_communicator(int& argc, char**& argv) {
  if (!launched_by_mpi_launcher()) return std::make_unique<serial_communicator>();
  return std::make_unique<mpi_communicator>(argc, argv);
}

}  // namespace swsph::engine
