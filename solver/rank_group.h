// The processes of one data-parallel job (docs: docs/cluster.md): under `mpirun -np N ssli ...` the
// N MPI ranks of MPI_COMM_WORLD, otherwise a single rank. Built on Open MPI when CMake finds it
// (SSLI_HAVE_MPI); without MPI every call is the one-rank case, so the same code runs with or
// without a launcher.
//
// Every collective here is deterministic: results depend on the values and
// the rank count only, never on timing, so a run is the same bytes run to
// run. SumInRankOrder() adds the ranks' vectors element by element in rank
// order, ((0 + v_0) + v_1) + ... + v_{N-1}, exactly the order a single
// process uses for N shards (nets/sharded_step.h), which is what makes an
// N-rank run bit-identical to a one-process run with N shards. It moves
// the ring-allreduce volume, 2 (N-1)/N x bytes per rank: a reduce-scatter
// (each rank sums one 1/N chunk of the vector from every rank's copy, in
// rank order) then an all-gather of the summed chunks.
//
// A collective that fails (a rank died: Open MPI then ends the job; or a
// transport error) returns false with MPI's message. Ranks that must stop
// for a reason of their own (a bad record, a non-finite step) say so in
// the data they exchange (see ExchangeStatus), so that all ranks stop at
// the same step with the same message instead of waiting on each other.
//
//   RankGroup::Init(&argc, &argv);            // main(), before flags
//   RankGroup& ranks = RankGroup::World();
//   std::vector<float> g = LocalGradient();
//   if (!ranks.SumInRankOrder(g.data(), g.size(), &error)) ...
//   RankGroup::Finalize();                    // main(), at exit
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace ssli::solver {

class RankGroup {
 public:
  // Starts MPI when the process was launched by mpirun (and MPI is built
  // in); a no-op otherwise. Call once, first thing in main().
  static void Init(int* argc, char*** argv);
  // Ends MPI cleanly (all ranks must call it).
  static void Finalize();
  // Ends every rank of the job at once with `exit_code` (after printing a
  // message): for a rank that cannot continue while the others may be
  // inside a collective. With one rank, std::exit(exit_code).
  [[noreturn]] static void AbortAll(int exit_code);
  // The job's ranks (MPI_COMM_WORLD, or one rank).
  static RankGroup& World();
  // Whether this build has MPI ("Open MPI 4.1.4" or "no MPI").
  static std::string Description();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool is_root() const { return rank_ == 0; }

  // values[0, n) of every rank become, on every rank, their sum in rank
  // order (see the header comment). n must be equal on all ranks.
  bool SumInRankOrder(float* values, int64_t n, std::string* error);
  // Every rank's `local` (any length), concatenated in rank order, on every
  // rank; offsets (size() + 1 entries) delimit rank r's part.
  bool AllGather(const std::vector<double>& local, std::vector<double>* all,
                 std::vector<int64_t>* offsets, std::string* error);
  // The root's `bytes` on every rank (for a message or a small blob).
  bool Broadcast(std::string* bytes, std::string* error);
  // Agrees on whether every rank can go on: true on all ranks iff `ok` on
  // all; otherwise false everywhere and *message is the lowest failing
  // rank's `message`, prefixed "rank R: " when there are several ranks.
  bool ExchangeStatus(bool ok, std::string* message);

  // Whether RankOrderSums may be used: several ranks, and MPI started with
  // MPI_THREAD_FUNNELED or more (the sums' calls come from the main thread
  // while other threads sweep; Init() asks for that level).
  bool overlapped_sums_supported() const { return size_ > 1 && funneled_; }

  // Wall seconds spent inside the collectives above (waiting for the other
  // ranks included) and bytes this rank sent, since the start.
  // (RankOrderSums: the time its calls block, not the time sums are in
  // flight behind other work.)
  double communication_seconds() const { return communication_seconds_; }
  int64_t bytes_sent() const { return bytes_sent_; }
  // The part of communication_seconds() spent summing gradients
  // (SumInRankOrder and RankOrderSums): what the backward pass did not hide.
  double gradient_sum_seconds() const { return gradient_sum_seconds_; }
  // Of the floats RankOrderSums summed, the fraction whose sums were complete
  // when Finish() was called, i.e. hidden behind the caller's work (0 when
  // none ran).
  double hidden_sum_fraction() const {
    return overlapped_floats_ > 0 ? static_cast<double>(hidden_floats_) / overlapped_floats_ : 0.0;
  }

 private:
  friend class RankOrderSums;
  RankGroup(int rank, int size, bool funneled) : rank_(rank), size_(size), funneled_(funneled) {}
  int rank_ = 0;
  int size_ = 1;
  bool funneled_ = false;
  double communication_seconds_ = 0;
  double gradient_sum_seconds_ = 0;
  int64_t bytes_sent_ = 0;
  int64_t overlapped_floats_ = 0;
  int64_t hidden_floats_ = 0;
};

// Several SumInRankOrder()s in flight at once, each as MPI-3 non-blocking
// collectives (MPI_Ialltoallv, then MPI_Iallgatherv) with the same
// arithmetic, so a sum overlaps with other work and gives the same bits.
// Every rank must Start() the same sums (same lengths) in the same order;
// the two phases run on two communicators of their own, each in Start()
// order, so ranks whose sums complete at different times still match.
// Progress() advances sums whose collective completed (MPI_Test) and never
// blocks; call it often (the caller's thread, the one that called
// RankGroup::Init). A failure (an MPI error, or Abandon()) while sums are
// in flight stops every rank: the others would wait forever on this rank's
// part, so it is printed and the job aborted (MPI_Abort).
//
//   RankOrderSums sums(&RankGroup::World());
//   sums.Start(bucket0, n0);  ...  sums.Progress();  ...  sums.Start(bucket1, n1);
//   sums.Finish();            // every bucket holds its rank-order sum
class RankOrderSums {
 public:
  // ranks->overlapped_sums_supported() must hold.
  explicit RankOrderSums(RankGroup* ranks);
  // Abandon()s sums still in flight.
  ~RankOrderSums();
  RankOrderSums(const RankOrderSums&) = delete;
  RankOrderSums& operator=(const RankOrderSums&) = delete;

  // Starts summing values[0, n) across the ranks; values stay untouched by
  // the caller until Finish().
  void Start(float* values, int64_t n);
  void Progress();
  // Blocks until every started sum is complete.
  void Finish();
  // Prints "rank R: <reason>" and ends every rank of the job.
  [[noreturn]] void Abandon(const std::string& reason);

  int started() const { return static_cast<int>(sums_.size()); }
  int completed() const { return completed_; }

 private:
  struct Sum;
  void Check(int code, const char* what);
  void Advance(Sum* sum, bool wait);

  RankGroup* ranks_;
  std::vector<std::unique_ptr<Sum>> sums_;
  size_t next_gather_ = 0;  // the first sum whose all-gather is not started
  int completed_ = 0;
};

// "2 ranks x 1 thread", the first line of a run's output and log.
std::string RanksAndThreads(int ranks, int threads);

}  // namespace ssli::solver
