// The loops of the kernels, on the OpenMP team or in the calling thread.
// Internal to the kernels library (header-only, so a test can include it).
//
// A loop that runs on one thread does not enter a parallel region at all:
// libgomp ends every region, also one whose `if` clause is false, at a
// barrier whose futex wake is a system call (1.1 us per region here,
// docs/kernels.md "Regions of one thread"), and an evaluation's single-
// threaded workers run about a million kernel loops.
#pragma once

#include <omp.h>

#include <cstdint>

namespace ssli::nets::kernels::internal {

// Worth starting threads for this many scalar operations? Never inside an
// active parallel region (a shard of the sharded step runs its kernels on
// the shard's thread).
inline bool Parallel(int64_t work) {
  return work >= 32768 && omp_get_max_threads() > 1 && !omp_in_parallel();
}

// body(i) for every i in [0, n): split statically over the team when
// `parallel`, else in order on this thread.
template <typename Body>
void ForEach(bool parallel, int64_t n, const Body& body) {
  if (parallel) {
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < n; ++i) body(i);
  } else {
    for (int64_t i = 0; i < n; ++i) body(i);
  }
}

// [begin, end) of thread t of `threads` in OpenMP's schedule(static) split
// of [0, n): the first n % threads threads get one index more.
struct StaticRange {
  StaticRange(int64_t n, int64_t t, int64_t threads) {
    const int64_t q = n / threads, extra = n % threads;
    begin = t * q + (t < extra ? t : extra);
    end = begin + q + (t < extra ? 1 : 0);
  }
  int64_t begin, end;
};

// body(thread, begin, end) for each thread of a team of (at most) `threads`
// on its StaticRange of [0, n) when `parallel`, else body(0, 0, n) on this
// thread: for loops that keep per-thread state (partial sums, buffers).
// Not `omp for` inside one region: called serially inside an enclosing
// region (a shard), that loop would bind to the enclosing team.
template <typename Body>
void ForThreadRanges(bool parallel, int threads, int64_t n, const Body& body) {
  if (!parallel) {
    body(0, int64_t{0}, n);
    return;
  }
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const StaticRange range(n, t, omp_get_num_threads());
    body(t, range.begin, range.end);
  }
}

// body(begin, end) over ForThreadRanges' ranges: for loops whose inner work
// is one vector loop over the range.
template <typename Body>
void ForRanges(bool parallel, int64_t n, const Body& body) {
  ForThreadRanges(parallel, omp_get_max_threads(), n,
                  [&](int, int64_t begin, int64_t end) { body(begin, end); });
}

}  // namespace ssli::nets::kernels::internal
