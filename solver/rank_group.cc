#include "solver/rank_group.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include <glog/logging.h>

#if defined(SSLI_HAVE_MPI)
#include <mpi.h>
#endif

namespace ssli::solver {
namespace {

[[maybe_unused]] bool mpi_started = false;   // MPI_Init was called (MPI builds only)
[[maybe_unused]] bool mpi_funneled = false;  // ... and gave MPI_THREAD_FUNNELED or more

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

// The communicators of RankOrderSums' two phases (duplicates of
// MPI_COMM_WORLD): each phase is started in the same order on every rank,
// but one rank may start sum k's all-gather before sum k+1's reduce-scatter
// and another after, which on one communicator would mismatch.
MPI_Comm scatter_comm = MPI_COMM_NULL;
MPI_Comm gather_comm = MPI_COMM_NULL;

// The counts of a rank-order sum of n values over `size` ranks, as seen by
// `rank`: it sends chunk k to rank k and receives its own chunk from each.
struct ChunkCounts {
  std::vector<int> send_counts, send_offsets, receive_counts, receive_offsets;
  int64_t mine = 0;  // this rank's chunk length
  int64_t begin = 0;
  ChunkCounts(int64_t n, int size, int rank)
      : send_counts(size), send_offsets(size), receive_counts(size), receive_offsets(size) {
    begin = ChunkBegin(n, size, rank);
    mine = ChunkBegin(n, size, rank + 1) - begin;
    for (int k = 0; k < size; ++k) {
      send_offsets[k] = static_cast<int>(ChunkBegin(n, size, k));
      send_counts[k] = static_cast<int>(ChunkBegin(n, size, k + 1) - ChunkBegin(n, size, k));
      receive_counts[k] = static_cast<int>(mine);
      receive_offsets[k] = static_cast<int>(k * mine);
    }
  }
};

// out[i] = ((0 + chunk_0[i]) + chunk_1[i]) + ...: the rank-order sum of the
// chunks every rank sent this one.
void AddInRankOrder(const std::vector<float>& chunks, int64_t mine, int size, float* out) {
  for (int64_t i = 0; i < mine; ++i) {
    float sum = 0.0f;
    for (int k = 0; k < size; ++k) sum += chunks[static_cast<size_t>(k) * mine + i];
    out[i] = sum;
  }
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
  // FUNNELED: only the main thread calls MPI, while OpenMP threads sweep
  // shards (RankOrderSums runs during the sweep).
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  mpi_started = true;
  mpi_funneled = provided >= MPI_THREAD_FUNNELED;
  if (mpi_funneled) {
    MPI_Comm_dup(MPI_COMM_WORLD, &scatter_comm);
    MPI_Comm_dup(MPI_COMM_WORLD, &gather_comm);
    MPI_Comm_set_errhandler(scatter_comm, MPI_ERRORS_RETURN);
    MPI_Comm_set_errhandler(gather_comm, MPI_ERRORS_RETURN);
  }
#else
  (void)argc;
  (void)argv;
#endif
}

void RankGroup::Finalize() {
#if defined(SSLI_HAVE_MPI)
  if (scatter_comm != MPI_COMM_NULL) MPI_Comm_free(&scatter_comm);
  if (gather_comm != MPI_COMM_NULL) MPI_Comm_free(&gather_comm);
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
    return new RankGroup(rank, size, mpi_funneled);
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
  ScopedTimer sum_timer(&gradient_sum_seconds_);
  bytes_sent_ += 2 * (n - n / size_) * static_cast<int64_t>(sizeof(float));
  ChunkCounts c(n, size_, rank_);
  std::vector<float> chunks(static_cast<size_t>(c.mine) * size_);
  if (!Check(MPI_Alltoallv(values, c.send_counts.data(), c.send_offsets.data(), MPI_FLOAT,
                           chunks.data(), c.receive_counts.data(), c.receive_offsets.data(),
                           MPI_FLOAT, MPI_COMM_WORLD),
             "gradient reduce-scatter (MPI_Alltoallv)", error)) {
    return false;
  }
  AddInRankOrder(chunks, c.mine, size_, values + c.begin);
  return Check(MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, values, c.send_counts.data(),
                              c.send_offsets.data(), MPI_FLOAT, MPI_COMM_WORLD),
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

// ---- RankOrderSums ----

struct RankOrderSums::Sum {
  enum Phase { kScattering, kScattered, kGathering, kDone };
  float* values = nullptr;
  int64_t n = 0;
  Phase phase = kScattering;
#if defined(SSLI_HAVE_MPI)
  ChunkCounts counts;
  std::vector<float> chunks;
  MPI_Request request = MPI_REQUEST_NULL;
  Sum(float* v, int64_t count, int size, int rank)
      : values(v), n(count), counts(count, size, rank) {}
#endif
};

RankOrderSums::RankOrderSums(RankGroup* ranks) : ranks_(ranks) {
  CHECK(ranks->overlapped_sums_supported()) << "RankOrderSums needs MPI_THREAD_FUNNELED ranks";
}

RankOrderSums::~RankOrderSums() {
  if (completed_ < started()) Abandon("gradient sums left in flight");
}

void RankOrderSums::Abandon(const std::string& reason) {
  std::fprintf(stderr, "rank %d: %s (%d of %d gradient sums in flight): stopping every rank\n",
               ranks_->rank(), reason.c_str(), started() - completed_, started());
  std::fflush(stderr);
  RankGroup::AbortAll(1);
}

void RankOrderSums::Check(int code, const char* what) {
#if defined(SSLI_HAVE_MPI)
  std::string error;
  if (!ssli::solver::Check(code, what, &error)) Abandon(error);
#else
  (void)code;
  (void)what;
#endif
}

void RankOrderSums::Start(float* values, int64_t n) {
#if defined(SSLI_HAVE_MPI)
  ScopedTimer timer(&ranks_->communication_seconds_);
  ScopedTimer sum_timer(&ranks_->gradient_sum_seconds_);
  const int size = ranks_->size();
  ranks_->bytes_sent_ += 2 * (n - n / size) * static_cast<int64_t>(sizeof(float));
  sums_.push_back(std::make_unique<Sum>(values, n, size, ranks_->rank()));
  Sum& s = *sums_.back();
  s.chunks.resize(static_cast<size_t>(s.counts.mine) * size);
  Check(MPI_Ialltoallv(values, s.counts.send_counts.data(), s.counts.send_offsets.data(), MPI_FLOAT,
                       s.chunks.data(), s.counts.receive_counts.data(),
                       s.counts.receive_offsets.data(), MPI_FLOAT, scatter_comm, &s.request),
        "gradient reduce-scatter (MPI_Ialltoallv)");
#else
  (void)values;
  (void)n;
#endif
}

void RankOrderSums::Advance(Sum* sum, bool wait) {
#if defined(SSLI_HAVE_MPI)
  if (sum->phase == Sum::kScattering || sum->phase == Sum::kGathering) {
    int done = 1;
    if (wait) {
      Check(MPI_Wait(&sum->request, MPI_STATUS_IGNORE), "gradient sum (MPI_Wait)");
    } else {
      Check(MPI_Test(&sum->request, &done, MPI_STATUS_IGNORE), "gradient sum (MPI_Test)");
    }
    if (done && sum->phase == Sum::kScattering) {
      AddInRankOrder(sum->chunks, sum->counts.mine, ranks_->size(),
                     sum->values + sum->counts.begin);
      sum->chunks = {};
      sum->phase = Sum::kScattered;
    } else if (done) {
      sum->phase = Sum::kDone;
      ++completed_;
    }
  }
  // All-gathers start in Start() order (see gather_comm).
  while (next_gather_ < sums_.size() && sums_[next_gather_]->phase == Sum::kScattered) {
    Sum& s = *sums_[next_gather_++];
    Check(MPI_Iallgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, s.values, s.counts.send_counts.data(),
                          s.counts.send_offsets.data(), MPI_FLOAT, gather_comm, &s.request),
          "gradient all-gather (MPI_Iallgatherv)");
    s.phase = Sum::kGathering;
  }
#else
  (void)sum;
  (void)wait;
#endif
}

void RankOrderSums::Progress() {
  if (completed_ == started()) return;
  ScopedTimer timer(&ranks_->communication_seconds_);
  ScopedTimer sum_timer(&ranks_->gradient_sum_seconds_);
  for (const std::unique_ptr<Sum>& sum : sums_) {
    if (sum->phase != Sum::kDone) Advance(sum.get(), /*wait=*/false);
  }
}

void RankOrderSums::Finish() {
  ScopedTimer timer(&ranks_->communication_seconds_);
  ScopedTimer sum_timer(&ranks_->gradient_sum_seconds_);
  for (const std::unique_ptr<Sum>& sum : sums_) {
    ranks_->overlapped_floats_ += sum->n;
    if (sum->phase == Sum::kDone) ranks_->hidden_floats_ += sum->n;
  }
  for (const std::unique_ptr<Sum>& sum : sums_) {
    while (sum->phase != Sum::kDone) Advance(sum.get(), /*wait=*/true);
  }
}

std::string RanksAndThreads(int ranks, int threads) {
  return std::to_string(ranks) + (ranks == 1 ? " rank" : " ranks") + " x " +
         std::to_string(threads) + (threads == 1 ? " thread" : " threads");
}

}  // namespace ssli::solver
