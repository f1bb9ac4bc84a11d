// The training step `ssli train` runs, timed: NetObjective::Evaluate (read
// the batch from the cache, forward, the SPEC §6 losses, backward) on the
// first --batch records of a labeled cache, configured by the trainer's own
// PrepareTrainingObjective for `--threads=N [--shards=S]`, so the figure is
// that of the command (intra-op kernels for one shard, the sharded step for
// several). No optimiser step (as bench/pytorch/twin_bench.py).
//
//   train_command_bench --cache=train.cache [--threads=1,2] [--shards=0]
//                       [--batch=32] [--steps=4] [--warmup=2] [--pretext]
//                       [--net_width=128]
//
// Prints one line per thread count in nets_train_bench's key=value format
// (parallel=ssli_train), which bench/compare_pytorch.sh and
// bench/busy_machine.sh read:
//   ssli mode=train parallel=ssli_train threads=2 batch=32 step_ms=...
//   min_step_ms=...
//        cpu_ms=... scenes_per_s=... tape_peak_mb=0 ...
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <glog/logging.h>

#include "nets/ssli_net.h"
#include "solver/net_objective.h"
#include "solver/net_trainer.h"
#include "solver/net_variant.h"

namespace ssli::solver {
namespace {

double CpuSeconds() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

int Run(int argc, char** argv) {
  std::string cache_path;
  std::vector<int> threads = {1, 2};
  int shards = 0, batch = 32, steps = 4, warmup = 2, width = 128;
  bool pretext = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const size_t eq = arg.find('=');
    const std::string key = arg.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : arg.substr(eq + 1);
    if (key == "--cache")
      cache_path = value;
    else if (key == "--threads") {
      threads.clear();
      std::stringstream in(value);
      for (std::string t; std::getline(in, t, ',');) threads.push_back(std::stoi(t));
    } else if (key == "--shards")
      shards = std::stoi(value);
    else if (key == "--batch")
      batch = std::stoi(value);
    else if (key == "--steps")
      steps = std::stoi(value);
    else if (key == "--warmup")
      warmup = std::stoi(value);
    else if (key == "--net_width")
      width = std::stoi(value);
    else if (key == "--pretext")
      pretext = true;
    else {
      std::fprintf(stderr, "train_command_bench: unknown flag %s (see %s)\n", arg.c_str(),
                   __FILE__);
      return 2;
    }
  }
  std::string error;
  io::DatasetCacheReader cache;
  if (cache_path.empty() || !cache.Open(cache_path, &error)) {
    std::fprintf(stderr, "train_command_bench: --cache=LABELED_CACHE needed %s\n", error.c_str());
    return 2;
  }
  NetTrainingOptions options;
  if (!MakeNetVariant("baseline", pretext ? "all" : "none", "fixed", &options.net, &options.weights,
                      &error) ||
      (width != 128 && !SetNetWidth(width, &options.net, &error))) {
    std::fprintf(stderr, "train_command_bench: %s\n", error.c_str());
    return 2;
  }
  const nets::SsliNet net(options.net);
  nets::Parameters<float> params(net.layout());
  params.Initialize(1);
  std::vector<int64_t> records(std::min<int>(batch, cache.size()));
  std::iota(records.begin(), records.end(), 0);
  std::vector<float> gradient(params.size());
  for (int t : threads) {
    options.threads = t;
    options.shards = shards;
    options.adam.batch_size = static_cast<int>(records.size());  // the default shard count's
    NetObjective objective(&net, &cache, PrepareTrainingObjective(options, &RankGroup::World()));
    std::vector<double> wall, cpu;
    for (int s = 0; s < warmup + steps; ++s) {
      const auto start = std::chrono::steady_clock::now();
      const double c0 = CpuSeconds();
      ObjectiveEvaluation evaluation;
      if (!objective.Evaluate(records, params.values(), &evaluation, gradient.data())) {
        std::fprintf(stderr, "train_command_bench: evaluation failed %s\n",
                     objective.data_error().c_str());
        return 1;
      }
      if (s < warmup) continue;
      wall.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      cpu.push_back(CpuSeconds() - c0);
    }
    if (wall.empty()) continue;
    std::vector<double> sorted = wall;
    std::sort(sorted.begin(), sorted.end());
    std::sort(cpu.begin(), cpu.end());
    const double median = sorted[sorted.size() / 2];
    std::printf(
        "ssli mode=train parallel=ssli_train threads=%d shards=%d "
        "batch=%zu pretext=%d "
        "step_ms=%.1f min_step_ms=%.1f cpu_ms=%.1f scenes_per_s=%.2f "
        "tape_peak_mb=0\n",
        t, objective.total_shards(), records.size(), pretext ? 1 : 0, 1e3 * median,
        1e3 * sorted.front(), 1e3 * cpu[cpu.size() / 2], records.size() / median);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace
}  // namespace ssli::solver

int main(int argc, char** argv) {
  FLAGS_logtostderr = true;
  google::InitGoogleLogging(argv[0]);
  return ssli::solver::Run(argc, argv);
}
