// The gradient sum of data-parallel training (solver/rank_group.h) alone:
// RankGroup::SumInRankOrder of a float vector the size of the paper model's
// gradient (2,108,073 parameters, 8.4 MB), timed on every rank, next to
// Open MPI's own MPI_Allreduce of the same vector (whose summation order is
// not fixed), and the same sum in buckets (RankOrderSums, all started at
// once then waited for: the cost of cutting the sum, without the overlap
// with the backward pass that buckets are for). Run under mpirun:
//
//   mpirun -np 2 build/bench/allreduce_bench [--floats=2108073] [--repeats=20]
//       [--bucket_bytes=1048576]
//
// Prints (rank 0) one line per method: median and fastest milliseconds,
// bytes sent per rank, and the effective bus bandwidth 2 (N-1)/N x bytes /
// time.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#if defined(SSLI_HAVE_MPI)
#include <mpi.h>
#endif

#include "solver/rank_group.h"

namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  using ssli::solver::RankGroup;
  RankGroup::Init(&argc, &argv);
  RankGroup& ranks = RankGroup::World();
  int64_t floats = 2108073;
  int repeats = 20;
  int64_t bucket_bytes = int64_t{1} << 20;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--floats=", 0) == 0)
      floats = std::stoll(arg.substr(9));
    else if (arg.rfind("--repeats=", 0) == 0)
      repeats = std::stoi(arg.substr(10));
    else if (arg.rfind("--bucket_bytes=", 0) == 0)
      bucket_bytes = std::stoll(arg.substr(15));
  }
  std::vector<float> values(floats);
  std::string error;
  auto report = [&](const char* method, const std::vector<double>& seconds) {
    if (!ranks.is_root()) return;
    const double bytes = 4.0 * floats;
    const double bus = 2.0 * (ranks.size() - 1) / ranks.size() * bytes;
    const double median = Median(seconds);
    std::printf(
        "allreduce method=%s ranks=%d floats=%lld median_ms=%.2f min_ms=%.2f "
        "bytes_sent_per_rank=%.0f bus_gb_per_s=%.2f\n",
        method, ranks.size(), static_cast<long long>(floats), 1e3 * median,
        1e3 * *std::min_element(seconds.begin(), seconds.end()), bus, bus / median / 1e9);
  };
  std::vector<double> ordered, library, bucketed;
  for (int r = 0; r < repeats + 2; ++r) {
    for (int64_t i = 0; i < floats; ++i) values[i] = 1e-3f * static_cast<float>((i + r) % 1000);
    const auto start = std::chrono::steady_clock::now();
    if (!ranks.SumInRankOrder(values.data(), floats, &error)) {
      std::fprintf(stderr, "allreduce_bench: %s\n", error.c_str());
      RankGroup::AbortAll(1);
    }
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (r >= 2) ordered.push_back(s);
    if (ranks.overlapped_sums_supported()) {
      const int64_t bucket = std::max<int64_t>(1, bucket_bytes / 4);
      const auto t0 = std::chrono::steady_clock::now();
      ssli::solver::RankOrderSums sums(&ranks);
      for (int64_t end = floats; end > 0; end -= bucket) {
        const int64_t begin = std::max<int64_t>(0, end - bucket);
        sums.Start(values.data() + begin, end - begin);
      }
      sums.Finish();
      const double b = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (r >= 2) bucketed.push_back(b);
    }
#if defined(SSLI_HAVE_MPI)
    if (ranks.size() > 1) {
      const auto t0 = std::chrono::steady_clock::now();
      MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(floats), MPI_FLOAT, MPI_SUM,
                    MPI_COMM_WORLD);
      const double l = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (r >= 2) library.push_back(l);
    }
#endif
  }
  report("sum_in_rank_order", ordered);
  if (!bucketed.empty()) report("rank_order_buckets", bucketed);
  if (!library.empty()) report("mpi_allreduce", library);
  RankGroup::Finalize();
  return 0;
}
