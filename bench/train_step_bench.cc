// Training-step throughput of the whole training objective (SPEC §5/§6,
// solver/net_objective.h) on a labeled dataset cache: Adam steps of
// --batch scenes through SolveAdam, with the median time per phase (data =
// reading and collating the batch from the cache, forward = network and
// losses, backward = the pretext and main sweeps, update = Adam) and
// scenes/s, for each thread count.
//
//   train_step_bench --cache=out/labels/dataset.cache [--batch=32] [--threads=1,2]
//                    [--steps=6] [--warmup=1] [--pretext=none|all|rg,...] [--variant=baseline]
//
// Only full batches are timed (an epoch's last, partial batch is skipped).
// Each measurement is one line of key=value pairs starting with "ssli".
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <glog/logging.h>

#include "io/dataset_cache.h"
#include "nets/isa.h"
#include "nets/kernels/kernels.h"
#include "nets/ssli_net.h"
#include "solver/adam_solver.h"
#include "solver/net_objective.h"
#include "solver/net_variant.h"

namespace ssli::solver::bench {
namespace {

struct Flags {
  std::string cache;
  int batch = 32;
  std::vector<int> threads = {1, 2};
  int steps = 6;
  int warmup = 1;
  std::string pretext = "none";
  std::string variant = "baseline";
};

bool ParseFlags(int argc, char** argv, Flags* f) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const size_t eq = arg.find('=');
    const std::string key = arg.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : arg.substr(eq + 1);
    if (key == "--cache") {
      f->cache = value;
    } else if (key == "--batch") {
      f->batch = std::stoi(value);
    } else if (key == "--threads") {
      f->threads.clear();
      std::stringstream in(value);
      for (std::string t; std::getline(in, t, ',');) f->threads.push_back(std::stoi(t));
    } else if (key == "--steps") {
      f->steps = std::stoi(value);
    } else if (key == "--warmup") {
      f->warmup = std::stoi(value);
    } else if (key == "--pretext") {
      f->pretext = value;
    } else if (key == "--variant") {
      f->variant = value;
    } else {
      std::fprintf(stderr, "train_step_bench: unknown flag %s (see %s)\n", arg.c_str(), __FILE__);
      return false;
    }
  }
  if (f->cache.empty() || f->batch < 1 || f->steps < 1 || f->warmup < 0 || f->threads.empty()) {
    std::fprintf(stderr, "train_step_bench: --cache=FILE required; --batch, --steps >= 1\n");
    return false;
  }
  return true;
}

double CpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Process CPU time of each iteration (from one callback call to the next):
// with one thread it stays near the wall time on an idle machine and does
// not grow when other processes share the cores.
class CpuTimeCallback final : public IterationCallback {
 public:
  CpuTimeCallback() : last_(CpuSeconds()) {}
  CallbackReturnType operator()(const IterationContext&) override {
    const double now = CpuSeconds();
    seconds_.push_back(now - last_);
    last_ = now;
    return CallbackReturnType::kContinue;
  }
  const std::vector<double>& seconds() const { return seconds_; }

 private:
  double last_;
  std::vector<double> seconds_;
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

int Run(const Flags& flags) {
  std::string error;
  io::DatasetCacheReader cache;
  if (!cache.Open(flags.cache, &error)) {
    std::fprintf(stderr, "train_step_bench: %s\n", error.c_str());
    return 1;
  }
  if (cache.size() < flags.batch) {
    std::fprintf(stderr, "train_step_bench: %s holds %d scenes, fewer than --batch=%d\n",
                 flags.cache.c_str(), cache.size(), flags.batch);
    return 1;
  }
  nets::NetConfig config;
  losses::LossWeights weights;
  if (!MakeNetVariant(flags.variant, flags.pretext, &config, &weights, &error)) {
    std::fprintf(stderr, "train_step_bench: %s\n", error.c_str());
    return 1;
  }
  const nets::SsliNet net(config);
  NetObjectiveOptions options;
  options.weights = weights;
  for (int threads : flags.threads) {
    nets::kernels::SetNumThreads(threads);
    NetObjective objective(&net, &cache, options);
    nets::Parameters<float> params(net.layout());
    params.Initialize(1);
    AdamOptions adam;
    adam.batch_size = flags.batch;
    adam.drop_last_batch = true;
    adam.max_epochs = 1000000;
    adam.max_iterations = flags.warmup + flags.steps;
    CpuTimeCallback cpu;
    adam.callbacks = {&cpu};
    AdamState state;
    TrainingSummary summary;
    SolveAdam(adam, &objective, params.values(), &state, &summary);
    if (!summary.IsSolutionUsable() || summary.num_rejected > 0) {
      std::fprintf(stderr, "train_step_bench: %s\n", summary.BriefReport().c_str());
      return 1;
    }
    std::vector<double> data, forward, backward, update, step, cpu_step;
    for (size_t i = flags.warmup; i < summary.records.size(); ++i) {
      const IterationRecord& r = summary.records[i];
      data.push_back(r.times.data);
      forward.push_back(r.times.forward);
      backward.push_back(r.times.backward);
      update.push_back(r.times.update);
      step.push_back(r.iteration_seconds);
      cpu_step.push_back(cpu.seconds()[i]);
    }
    std::printf(
        "ssli threads=%d batch=%d variant=%s pretext=%s params=%lld steps=%zu step_ms=%.1f "
        "min_step_ms=%.1f cpu_ms=%.1f data_ms=%.1f forward_ms=%.1f backward_ms=%.1f update_ms=%.1f "
        "scenes_per_s=%.2f isa=\"%s\"\n",
        threads, flags.batch, flags.variant.c_str(), flags.pretext.c_str(),
        static_cast<long long>(params.size()), step.size(), 1e3 * Median(step),
        1e3 * *std::min_element(step.begin(), step.end()), 1e3 * Median(cpu_step),
        1e3 * Median(data), 1e3 * Median(forward), 1e3 * Median(backward), 1e3 * Median(update),
        flags.batch / Median(step), nets::DescribeIsa().c_str());
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace
}  // namespace ssli::solver::bench

int main(int argc, char** argv) {
  FLAGS_logtostderr = true;
  google::InitGoogleLogging(argv[0]);
  ssli::solver::bench::Flags flags;
  if (!ssli::solver::bench::ParseFlags(argc, argv, &flags)) return 2;
  return ssli::solver::bench::Run(flags);
}
