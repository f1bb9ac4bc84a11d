// The kernels' loops (nets/kernels/parallel_loops.h): a loop of one thread
// enters no parallel region, a parallel loop splits its indices exactly as
// OpenMP's schedule(static) does (so the per-thread partial sums of the
// kernels keep their bits), and inside an enclosing region (a shard of the
// sharded step) a loop runs whole on the calling thread.
#include "nets/kernels/parallel_loops.h"

#include <omp.h>

#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

namespace ssli::nets::kernels::internal {
namespace {

// Sets the OpenMP thread count for one test.
class ThreadCount {
 public:
  explicit ThreadCount(int threads) : saved_(omp_get_max_threads()) {
    omp_set_num_threads(threads);
  }
  ~ThreadCount() { omp_set_num_threads(saved_); }

 private:
  int saved_;
};

TEST(ParallelLoopsTest, ParallelOnlyForEnoughWorkOnSeveralThreadsOutsideARegion) {
  {
    ThreadCount two(2);
    EXPECT_FALSE(Parallel(32767));
    EXPECT_TRUE(Parallel(32768));
    bool inside[2] = {true, true};
#pragma omp parallel num_threads(2)
    inside[omp_get_thread_num()] = Parallel(int64_t{1} << 30);
    EXPECT_FALSE(inside[0]);
    EXPECT_FALSE(inside[1]);
  }
  ThreadCount one(1);
  EXPECT_FALSE(Parallel(int64_t{1} << 30));
}

TEST(ParallelLoopsTest, SerialLoopsRunInOrderOnThisThreadWithoutARegion) {
  ThreadCount two(2);
  std::vector<int64_t> order;
  std::vector<int> levels;
  ForEach(false, 5, [&](int64_t i) {
    order.push_back(i);
    levels.push_back(omp_get_level());
  });
  EXPECT_EQ(order, (std::vector<int64_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(levels, std::vector<int>(5, 0));

  int calls = 0;
  ForThreadRanges(false, 2, 7, [&](int thread, int64_t begin, int64_t end) {
    ++calls;
    EXPECT_EQ(thread, 0);
    EXPECT_EQ(begin, 0);
    EXPECT_EQ(end, 7);
    EXPECT_EQ(omp_get_level(), 0);
  });
  EXPECT_EQ(calls, 1);
}

// Thread t of a 2-thread team: the indices OpenMP's schedule(static) gives it.
std::vector<int> StaticOwners(int64_t n) {
  std::vector<int> owner(n, -1);
#pragma omp parallel for schedule(static) num_threads(2)
  for (int64_t i = 0; i < n; ++i) owner[i] = omp_get_thread_num();
  return owner;
}

TEST(ParallelLoopsTest, ParallelLoopsSplitLikeScheduleStatic) {
  ThreadCount two(2);
  for (int64_t n : {0, 1, 2, 3, 7, 1000, 1001}) {
    const std::vector<int> expected = StaticOwners(n);
    std::vector<int> each(n, -1), ranges(n, -1), teams(n, -1);
    ForEach(true, n, [&](int64_t i) { each[i] = omp_get_thread_num(); });
    ForRanges(true, n, [&](int64_t begin, int64_t end) {
      for (int64_t i = begin; i < end; ++i) ranges[i] = omp_get_thread_num();
    });
    ForThreadRanges(true, 2, n, [&](int thread, int64_t begin, int64_t end) {
      EXPECT_EQ(thread, omp_get_thread_num());
      for (int64_t i = begin; i < end; ++i) teams[i] = thread;
    });
    EXPECT_EQ(each, expected) << "n = " << n;
    EXPECT_EQ(ranges, expected) << "n = " << n;
    EXPECT_EQ(teams, expected) << "n = " << n;
  }
  // The split by hand: 7 indices over 2 threads, 7 % 2 = 1 extra to thread 0.
  EXPECT_EQ(StaticRange(7, 0, 2).begin, 0);
  EXPECT_EQ(StaticRange(7, 0, 2).end, 4);
  EXPECT_EQ(StaticRange(7, 1, 2).begin, 4);
  EXPECT_EQ(StaticRange(7, 1, 2).end, 7);
}

TEST(ParallelLoopsTest, InsideARegionEachThreadRunsItsWholeLoop) {
  ThreadCount two(2);
  constexpr int64_t kN = 100000;
  std::vector<int64_t> sums(2, 0);
#pragma omp parallel num_threads(2)
  {
    const int t = omp_get_thread_num();
    // Thread 1 runs a second loop first: worksharing bound to the enclosing
    // team would pair the two threads' different loops.
    if (t == 1) ForEach(Parallel(kN), 3, [&](int64_t) {});
    ForThreadRanges(Parallel(kN), 2, kN, [&](int thread, int64_t begin, int64_t end) {
      EXPECT_EQ(thread, 0);
      for (int64_t i = begin; i < end; ++i) sums[t] += i;
    });
  }
  EXPECT_EQ(sums[0], kN * (kN - 1) / 2);
  EXPECT_EQ(sums[1], kN * (kN - 1) / 2);
}

}  // namespace
}  // namespace ssli::nets::kernels::internal
