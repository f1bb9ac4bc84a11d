#include "solver/rank_group.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>

#include <glog/logging.h>

#if defined(SSLI_HAVE_MPI)
#include <mpi.h>
#endif

namespace ssli::solver {
namespace {

[[maybe_unused]] bool mpi_started = false;  // MPI_Init was called (MPI builds only)

// Adds the wall time of its scope to *seconds.
class ScopedTimer {
 public:
  explicit ScopedTimer(double* seconds)
      : seconds_(seconds), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    *seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  double* seconds_;
  std::chrono::steady_clock::time_point start_;
};

#if defined(SSLI_HAVE_MPI)
// Chunk k of a vector of n values split over `parts` ranks: [begin, end).
int64_t ChunkBegin(int64_t n, int parts, int k) { return n * k / parts; }

bool Check(int code, const char* what, std::string* error) {
  if (code == MPI_SUCCESS) return true;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  *error = std::string("MPI ") + what + " failed: " + std::string(text, length);
  return false;
}
#endif

}  // namespace

void RankGroup::Init(int* argc, char*** argv) {
#if defined(SSLI_HAVE_MPI)
  // Only under a launcher: a plain `ssli ...` stays a process without MPI.
  if (std::getenv("OMPI_COMM_WORLD_SIZE") == nullptr && std::getenv("PMI_SIZE") == nullptr &&
      std::getenv("PMIX_RANK") == nullptr) {
    return;
  }
  MPI_Init(argc, argv);
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  mpi_started = true;
#else
  (void)argc;
  (void)argv;
#endif
}

void RankGroup::Finalize() {
#if defined(SSLI_HAVE_MPI)
  if (mpi_started) MPI_Finalize();
  mpi_started = false;
#endif
}

void RankGroup::AbortAll(int exit_code) {
#if defined(SSLI_HAVE_MPI)
  if (mpi_started && World().size() > 1) MPI_Abort(MPI_COMM_WORLD, exit_code);
#endif
  std::exit(exit_code);
}

RankGroup& RankGroup::World() {
  static RankGroup* world = [] {
    int rank = 0, size = 1;
#if defined(SSLI_HAVE_MPI)
    if (mpi_started) {
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
      MPI_Comm_size(MPI_COMM_WORLD, &size);
    }
#endif
    return new RankGroup(rank, size);
  }();
  return *world;
}

std::string RankGroup::Description() {
#if defined(SSLI_HAVE_MPI)
  char version[MPI_MAX_LIBRARY_VERSION_STRING];
  int length = 0;
  MPI_Get_library_version(version, &length);
  std::string text(version, length);
  return text.substr(0, text.find(','));
#else
  return "no MPI (single process)";
#endif
}

bool RankGroup::SumInRankOrder(float* values, int64_t n, std::string* error) {
  if (size_ == 1) {
    // The same arithmetic as the general case: 0 + v_0 (which turns -0 into
    // +0).
    for (int64_t i = 0; i < n; ++i) values[i] = 0.0f + values[i];
    return true;
  }
#if defined(SSLI_HAVE_MPI)
  ScopedTimer timer(&communication_seconds_);
  bytes_sent_ += 2 * (n - n / size_) * static_cast<int64_t>(sizeof(float));
  std::vector<int> send_counts(size_), send_offsets(size_), receive_counts(size_),
      receive_offsets(size_);
  const int64_t mine = ChunkBegin(n, size_, rank_ + 1) - ChunkBegin(n, size_, rank_);
  for (int k = 0; k < size_; ++k) {
    send_offsets[k] = static_cast<int>(ChunkBegin(n, size_, k));
    send_counts[k] = static_cast<int>(ChunkBegin(n, size_, k + 1) - ChunkBegin(n, size_, k));
    receive_counts[k] = static_cast<int>(mine);
    receive_offsets[k] = static_cast<int>(k * mine);
  }
  std::vector<float> chunks(static_cast<size_t>(mine) * size_);
  if (!Check(
          MPI_Alltoallv(values, send_counts.data(), send_offsets.data(), MPI_FLOAT, chunks.data(),
                        receive_counts.data(), receive_offsets.data(), MPI_FLOAT, MPI_COMM_WORLD),
          "gradient reduce-scatter (MPI_Alltoallv)", error)) {
    return false;
  }
  float* out = values + ChunkBegin(n, size_, rank_);
  for (int64_t i = 0; i < mine; ++i) {
    float sum = 0.0f;
    for (int k = 0; k < size_; ++k) sum += chunks[static_cast<size_t>(k) * mine + i];
    out[i] = sum;
  }
  return Check(MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, values, send_counts.data(),
                              send_offsets.data(), MPI_FLOAT, MPI_COMM_WORLD),
               "gradient all-gather (MPI_Allgatherv)", error);
#else
  *error = "built without MPI";
  return false;
#endif
}

bool RankGroup::AllGather(const std::vector<double>& local, std::vector<double>* all,
                          std::vector<int64_t>* offsets, std::string* error) {
  if (size_ == 1) {
    *all = local;
    *offsets = {0, static_cast<int64_t>(local.size())};
    return true;
  }
#if defined(SSLI_HAVE_MPI)
  ScopedTimer timer(&communication_seconds_);
  int count = static_cast<int>(local.size());
  bytes_sent_ += static_cast<int64_t>(local.size() * sizeof(double)) * (size_ - 1);
  std::vector<int> counts(size_), displacements(size_);
  if (!Check(MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD),
             "all-gather of counts", error)) {
    return false;
  }
  offsets->assign(size_ + 1, 0);
  for (int k = 0; k < size_; ++k) {
    displacements[k] = static_cast<int>((*offsets)[k]);
    (*offsets)[k + 1] = (*offsets)[k] + counts[k];
  }
  all->assign((*offsets)[size_], 0.0);
  return Check(MPI_Allgatherv(local.data(), count, MPI_DOUBLE, all->data(), counts.data(),
                              displacements.data(), MPI_DOUBLE, MPI_COMM_WORLD),
               "all-gather", error);
#else
  *error = "built without MPI";
  return false;
#endif
}

bool RankGroup::Broadcast(std::string* bytes, std::string* error) {
  if (size_ == 1) return true;
#if defined(SSLI_HAVE_MPI)
  ScopedTimer timer(&communication_seconds_);
  int64_t length = static_cast<int64_t>(bytes->size());
  if (!Check(MPI_Bcast(&length, 1, MPI_INT64_T, 0, MPI_COMM_WORLD), "broadcast", error)) {
    return false;
  }
  bytes->resize(length);
  return Check(MPI_Bcast(bytes->data(), static_cast<int>(length), MPI_CHAR, 0, MPI_COMM_WORLD),
               "broadcast", error);
#else
  *error = "built without MPI";
  return false;
#endif
}

bool RankGroup::ExchangeStatus(bool ok, std::string* message) {
  if (size_ == 1) return ok;
#if defined(SSLI_HAVE_MPI)
  ScopedTimer timer(&communication_seconds_);
  std::string error;
  std::vector<int> flags(size_);
  int mine = ok ? 1 : 0;
  if (!Check(MPI_Allgather(&mine, 1, MPI_INT, flags.data(), 1, MPI_INT, MPI_COMM_WORLD),
             "status exchange", &error)) {
    *message = error;
    return false;
  }
  const auto failed = std::find(flags.begin(), flags.end(), 0);
  if (failed == flags.end()) return true;
  const int root = static_cast<int>(failed - flags.begin());
  std::string text = rank_ == root ? *message : std::string();
  int64_t length = static_cast<int64_t>(text.size());
  if (!Check(MPI_Bcast(&length, 1, MPI_INT64_T, root, MPI_COMM_WORLD), "status broadcast",
             &error)) {
    *message = error;
    return false;
  }
  text.resize(length);
  if (!Check(MPI_Bcast(text.data(), static_cast<int>(length), MPI_CHAR, root, MPI_COMM_WORLD),
             "status broadcast", &error)) {
    *message = error;
    return false;
  }
  *message = "rank " + std::to_string(root) + ": " + text;
  return false;
#else
  return ok;
#endif
}

std::string RanksAndThreads(int ranks, int threads) {
  return std::to_string(ranks) + (ranks == 1 ? " rank" : " ranks") + " x " +
         std::to_string(threads) + (threads == 1 ? " thread" : " threads");
}

}  // namespace ssli::solver
