// Training-step and inference throughput of the SSL-Interactions network
// (SPEC §5, nets/ssli_net.h) at batch 32, in scenes per second, with the
// achieved GEMM FLOP rate, peak tape memory and peak RSS, next to the
// machine's measured float32 GEMM rate for 128-wide matrices.
//
// A training step is: tape reset, zero gradients, forward, a loss touching
// every output (sum of fixed random weights times reg, cls and the pretext
// outputs), backward (the pretext part restricted to SPEC §6's blocks). The
// optimiser is not included. Inference is the forward pass without
// recording.
//
//   nets_train_bench [--threads=1,2] [--batch=32] [--steps=6] [--warmup=2]
//                    [--actors=15] [--nodes=600] [--scales=1] [--pretext]
//                    [--mode=train,infer] [--cache=FILE] [--export_batch=FILE]
//                    [--gemm_rate] [--profile] [--parallel=intra,shards] [--shards=0]
//                    [--map_rows=read|all] [--precision=f32|bf16]
//
// --map_rows=all runs MapNet on every lane node (the reference order)
// instead of only the rows M2A reads (nets/map_rows.h, the default).
// --scales=1,2,4 multiplies actors and lane nodes per scene (and the box
// area, so densities and neighbour counts stay those of a real scene).
// --cache reads the first --batch scenes of a dataset cache instead of
// generating synthetic ones. --export_batch writes the batch for the twin.
// gemm_thread_ms and rounding_thread_ms are the thread-milliseconds per step
// multiplying in the products with k > 4 and rounding bf16 operands
// (kernels.h GemmThreadSeconds). Each training line ends with gradient_fnv=, a hash of the last
// step's gradients (bit-exact: two builds that must compute the same thing print the same hash).
// Each measurement is one line of key=value pairs starting with "ssli"; "ssli relations" and "ssli
// m2a_nodes" describe the batch's lane graph (the rows the sparse LaneConv paths of
// nets/ops_graph.h work on).
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <glog/logging.h>

#include "bench/nets_batch_file.h"
#include "io/dataset_cache.h"
#include "io/scene_tensors.h"
#include "nets/isa.h"
#include "nets/kernels/kernels.h"
#include "nets/map_net.h"
#include "nets/ops_basic.h"
#include "nets/precision.h"
#include "nets/sharded_step.h"
#include "nets/ssli_net.h"
#include "nets/synthetic_scene.h"

namespace ssli::nets::bench {
namespace {

struct Flags {
  std::vector<int> threads = {1, 2};
  int batch = 32;
  int steps = 6;
  int warmup = 2;
  int actors = 15;
  int nodes = 600;
  std::vector<int> scales = {1};
  bool pretext = false;
  std::vector<std::string> modes = {"train", "infer"};
  std::string cache;
  std::string export_batch;
  bool gemm_rate = false;
  bool profile = false;
  // "intra": one tape, kernels on --threads OpenMP threads; "shards": the
  // batch split into --shards tapes run in parallel on --threads threads
  // (nets/sharded_step.h).
  std::vector<std::string> parallel = {"intra", "shards"};
  int shards = 0;  // with --parallel=shards; 0: nets::DefaultShardCount, as `ssli train`
  MapNetRows map_rows = MapNetRows::kReadByM2A;
  Precision precision = Precision::kFloat32;
};

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

std::vector<int> Ints(const std::string& s) {
  std::vector<int> out;
  for (const std::string& item : Split(s)) out.push_back(std::stoi(item));
  return out;
}

bool ParseFlags(int argc, char** argv, Flags* f) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const size_t eq = arg.find('=');
    const std::string key = arg.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : arg.substr(eq + 1);
    if (key == "--threads")
      f->threads = Ints(value);
    else if (key == "--batch")
      f->batch = std::stoi(value);
    else if (key == "--steps")
      f->steps = std::stoi(value);
    else if (key == "--warmup")
      f->warmup = std::stoi(value);
    else if (key == "--actors")
      f->actors = std::stoi(value);
    else if (key == "--nodes")
      f->nodes = std::stoi(value);
    else if (key == "--scales")
      f->scales = Ints(value);
    else if (key == "--pretext")
      f->pretext = value.empty() || value == "true" || value == "1";
    else if (key == "--mode")
      f->modes = Split(value);
    else if (key == "--cache")
      f->cache = value;
    else if (key == "--export_batch")
      f->export_batch = value;
    else if (key == "--gemm_rate")
      f->gemm_rate = true;
    else if (key == "--profile")
      f->profile = true;
    else if (key == "--parallel")
      f->parallel = Split(value);
    else if (key == "--shards")
      f->shards = std::stoi(value);
    else if (key == "--precision") {
      std::string error;
      if (!ParsePrecision(value, &f->precision, &error)) {
        std::fprintf(stderr, "nets_train_bench: --precision: %s\n", error.c_str());
        return false;
      }
    } else if (key == "--map_rows" && (value == "read" || value == "all"))
      f->map_rows = value == "all" ? MapNetRows::kAll : MapNetRows::kReadByM2A;
    else {
      std::fprintf(stderr, "nets_train_bench: unknown flag %s (see the header of %s)\n",
                   arg.c_str(), __FILE__);
      return false;
    }
  }
  if (f->batch < 1 || f->steps < 0 || f->warmup < 0 || f->threads.empty()) {
    std::fprintf(stderr,
                 "nets_train_bench: --batch >= 1, --steps, --warmup >= 0 (0 steps: export only)\n");
    return false;
  }
  return true;
}

double PeakRssMb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0;
}

long MinorFaults() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

double CpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

double Seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct GemmShape {
  int m, n, k;
};

// GFLOP/s of C (m x n) = A (m x k) B^T, the best of 12 repetitions on the
// same operands (so a small product runs in cache): one product on
// `threads` threads (intra), or `threads` independent products at once, one
// per thread (shards). float32, or under --precision=bf16 oneDNN's bf16
// matmul alone on operands rounded beforehand (the roof a bf16 step's
// products could reach; their rounding is timed apart, rounding_thread_ms).
double GemmRate(int threads, bool sharded, GemmShape shape) {
  kernels::SetNumThreads(sharded ? 1 : threads);
  const int m = shape.m, k = shape.k, n = shape.n;
  const int copies = sharded ? threads : 1;
  std::vector<std::vector<float>> a(copies), b(copies), c(copies);
  std::mt19937 rng(1);
  for (int i = 0; i < copies; ++i) {
    a[i].resize(static_cast<size_t>(m) * k);
    b[i].resize(static_cast<size_t>(n) * k);
    c[i].resize(static_cast<size_t>(m) * n);
    for (float& v : a[i]) v = static_cast<float>(rng() % 1000) / 1000.0f;
    for (float& v : b[i]) v = static_cast<float>(rng() % 1000) / 1000.0f;
  }
  const bool bf16 = kernels::GemmRoundsToBfloat16(k);
  std::vector<std::vector<uint16_t>> a16(copies), b16(copies);
  for (int i = 0; bf16 && i < copies; ++i) {
    a16[i].resize(a[i].size());
    b16[i].resize(b[i].size());
    kernels::RoundToBfloat16(m, k, a[i].data(), k, a16[i].data());
    kernels::RoundToBfloat16(n, k, b[i].data(), k, b16[i].data());
  }
  // The best of many products over at least half a second: on a VM whose
  // host takes the cores away for milliseconds at a time, the best of a dozen
  // (30 ms) stayed under the products' own rate inside a training step.
  double best = 1e30;
  const auto start = std::chrono::steady_clock::now();
  for (int rep = 0; rep < 12 || Seconds(std::chrono::steady_clock::now() - start) < 0.5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for num_threads(copies) if (copies > 1)
    for (int i = 0; i < copies; ++i) {
      if (bf16) {
        kernels::GemmBfloat16(false, true, m, n, k, 1.0f, {nullptr, a16[i].data(), k},
                              {nullptr, b16[i].data(), k}, 0.0f, c[i].data(), n);
      } else {
        kernels::Gemm(false, true, m, n, k, 1.0f, a[i].data(), k, b[i].data(), k, 0.0f, c[i].data(),
                      n);
      }
    }
    best = std::min(best, Seconds(std::chrono::steady_clock::now() - t0));
  }
  return 2.0 * m * n * k * copies / best / 1e9;
}

// How many cores this process gets right now (the machine is shared): the
// throughput of a scalar loop on two threads over one, ~2.0 when both cores are free.
double CpuParallelism() {
  auto work = [] {
    volatile double sink = 0;
    double s = 0;
    for (int64_t i = 0; i < 60000000; ++i) s += static_cast<double>(i) * 1e-9;
    sink = s;
    (void)sink;
  };
  const auto t0 = std::chrono::steady_clock::now();
  work();
  const double one = Seconds(std::chrono::steady_clock::now() - t0);
  const auto t1 = std::chrono::steady_clock::now();
  std::thread a(work), b(work);
  a.join();
  b.join();
  return 2.0 * one / Seconds(std::chrono::steady_clock::now() - t1);
}

struct Batch {
  std::vector<io::SceneTensors> scenes;
  std::vector<const io::SceneTensors*> pointers;
  io::SceneBatch batch;
  std::vector<ActorPair> pairs;
  std::vector<std::vector<std::pair<int, int>>> local_pairs;
  std::vector<std::vector<ActorPair>> scene_pairs;  // local rows, per scene
};

bool LoadScenes(const Flags& flags, int scale, Batch* b, std::string* error) {
  if (!flags.cache.empty()) {
    io::DatasetCacheReader reader;
    if (!reader.Open(flags.cache, error)) return false;
    if (reader.size() < flags.batch) {
      *error = flags.cache + ": " + std::to_string(reader.size()) + " scenes, need " +
               std::to_string(flags.batch);
      return false;
    }
    for (int i = 0; i < flags.batch; ++i) {
      io::CachedScene scene;
      if (!reader.Read(i, &scene, error)) return false;
      b->scenes.push_back(std::move(scene.tensors));
    }
  } else {
    SyntheticSceneOptions options;
    options.actors = flags.actors * scale;
    options.lane_nodes = flags.nodes * scale;
    options.box = 100.0 * std::sqrt(static_cast<double>(scale));
    for (int i = 0; i < flags.batch; ++i) b->scenes.push_back(MakeSyntheticScene(options, 1 + i));
  }
  for (const io::SceneTensors& s : b->scenes) b->pointers.push_back(&s);
  b->batch = io::CollateScenes(b->pointers);
  // Pretext pairs: the target and its (up to) 3 nearest other actors.
  for (int s = 0; s < b->batch.num_scenes(); ++s) {
    const io::SceneTensors& t = b->scenes[s];
    std::vector<std::pair<double, int>> by_distance;
    for (int j = 1; j < t.num_actors(); ++j) by_distance.push_back({t.ctrs.row(j).norm(), j});
    std::sort(by_distance.begin(), by_distance.end());
    b->local_pairs.emplace_back();
    b->scene_pairs.emplace_back();
    for (size_t k = 0; k < by_distance.size() && k < 3; ++k) {
      b->local_pairs.back().push_back({0, by_distance[k].second});
      b->scene_pairs.back().push_back({0, by_distance[k].second});
      b->pairs.push_back(
          {b->batch.actor_offset[s], b->batch.actor_offset[s] + by_distance[k].second});
    }
  }
  return true;
}

// sum(W .* output), W a fixed pseudo-random pattern in [-1, 1]: a loss that
// reaches every output (element i of W depends only on i, so shards and the
// whole batch use the same kind of weights). Safe to call from shard threads.
template <typename T>
Var<T> WeightedSum(const Var<T>& v, void*) {
  Var<T> w = v.tape()->Constant(v.rows(), v.cols());
  for (int64_t i = 0; i < v.size(); ++i) {
    w.mutable_value()[i] =
        static_cast<T>(static_cast<int>((i * 2654435761u) % 2001) - 1000) / T(1000);
  }
  return Sum(Mul(v, w));
}

// Per lane relation (pre 1..32, suc 1..32, left, right): edges and the
// fraction of nodes that receive (u) / send (v) an edge -- the rows the
// sparse GraphConv path (nets/ops_graph.h) computes on.
void PrintRelations(const io::LaneGraph& graph) {
  const io::EdgeList* relations[kNumLaneRelations];
  for (int i = 0; i < io::kNumDilations; ++i) {
    relations[i] = &graph.pre[i];
    relations[io::kNumDilations + i] = &graph.suc[i];
  }
  relations[2 * io::kNumDilations] = &graph.left;
  relations[2 * io::kNumDilations + 1] = &graph.right;
  const int nodes = graph.num_nodes();
  std::printf("ssli relations nodes=%d (edges,u_frac,v_frac):", nodes);
  for (const io::EdgeList* r : relations) {
    std::vector<char> has_u(nodes, 0), has_v(nodes, 0);
    for (int e = 0; e < r->size(); ++e) {
      has_u[r->u[e]] = 1;
      has_v[r->v[e]] = 1;
    }
    const double u = std::count(has_u.begin(), has_u.end(), 1);
    const double v = std::count(has_v.begin(), has_v.end(), 1);
    std::printf(" %d,%.2f,%.2f", r->size(), nodes ? u / nodes : 0.0, nodes ? v / nodes : 0.0);
  }
  std::printf("\n");
}

// Lane nodes M2A reads (within m2a_distance of an actor of their scene),
// and those plus their one-hop neighbours over all relations (what the last
// MapNet block's LaneConv reads): the rows MapNet's last block and its
// first would need if MapNet were evaluated only where it is used.
void PrintUsedNodes(const io::SceneBatch& batch, double distance) {
  const io::LaneGraph& graph = batch.graph;
  const int nodes = graph.num_nodes();
  std::vector<char> used(nodes, 0);
  for (int s = 0; s < batch.num_scenes(); ++s) {
    for (int a = batch.actor_offset[s]; a < batch.actor_offset[s + 1]; ++a) {
      for (int n = batch.node_offset[s]; n < batch.node_offset[s + 1]; ++n) {
        const double dx = double{batch.ctrs(a, 0)} - graph.ctrs(n, 0);
        const double dy = double{batch.ctrs(a, 1)} - graph.ctrs(n, 1);
        if (dx * dx + dy * dy <= distance * distance) used[n] = 1;
      }
    }
  }
  std::vector<char> reach = used;
  auto spread = [&](const io::EdgeList& e) {
    for (int i = 0; i < e.size(); ++i) {
      if (used[e.u[i]]) reach[e.v[i]] = 1;
    }
  };
  for (int i = 0; i < io::kNumDilations; ++i) {
    spread(graph.pre[i]);
    spread(graph.suc[i]);
  }
  spread(graph.left);
  spread(graph.right);
  const double u = std::count(used.begin(), used.end(), 1);
  const double r = std::count(reach.begin(), reach.end(), 1);
  std::printf("ssli m2a_nodes used_frac=%.3f one_hop_frac=%.3f\n", nodes ? u / nodes : 0.0,
              nodes ? r / nodes : 0.0);
}

void Run(const Flags& flags, int scale, const Batch& b) {
  PrintRelations(b.batch.graph);
  PrintUsedNodes(b.batch, NetConfig().m2a_distance);
  NetConfig config;
  if (flags.pretext) config.pretext = {true, true, true, true};
  SsliNet net(config);
  net.set_map_net_rows(flags.map_rows);
  std::printf("ssli map_rows=%s\n", flags.map_rows == MapNetRows::kAll ? "all" : "read");
  Parameters<float> params(net.layout());
  params.Initialize(1);
  int edges = 0;
  for (int i = 0; i < io::kNumDilations; ++i)
    edges += b.batch.graph.pre[i].size() + b.batch.graph.suc[i].size();
  edges += b.batch.graph.left.size() + b.batch.graph.right.size();
  for (const std::string& mode : flags.modes) {
    const bool train = mode == "train";
    if (!train && mode != "infer") LOG(FATAL) << "--mode: train or infer, not " << mode;
    for (const std::string& parallel : flags.parallel) {
      const bool sharded = parallel == "shards";
      if (!sharded && parallel != "intra") LOG(FATAL) << "--parallel: intra or shards";
      for (int threads : flags.threads) {
        const int shards =
            flags.shards > 0 ? flags.shards : DefaultShardCount(b.batch.num_scenes(), threads);
        if (sharded && shards == 1 && flags.parallel.size() > 1) continue;  // same as intra
        kernels::SetNumThreads(sharded ? 1 : threads);
        Tape<float> tape;
        tape.set_recording(train);
        tape.set_profiling(flags.profile);
        ShardedStep<float> step(net, threads, shards);
        std::vector<double> times, cpu_times;
        double gemm_thread_s = 0, rounding_thread_s = 0;  // summed over the timed steps
        double flops = 0;
        long faults = 0;
        std::vector<double> shard_seconds;
        auto loss_of = [&](const NetOutputs<float>& out) {
          std::vector<ShardLoss<float>> losses;
          losses.push_back({Add(WeightedSum(out.reg, nullptr), WeightedSum(out.cls, nullptr))});
          if (flags.pretext) {
            Var<float> pretext = WeightedSum(out.pretext[0], nullptr);
            for (int t = 1; t < interact::kNumPretextTasks; ++t) {
              pretext = Add(pretext, WeightedSum(out.pretext[t], nullptr));
            }
            losses.push_back({pretext, SsliNet::PretextGradientMask()});
          }
          return losses;
        };
        for (int step_index = 0; step_index < flags.warmup + flags.steps; ++step_index) {
          const auto t0 = std::chrono::steady_clock::now();
          const double c0 = CpuSeconds();
          const long f0 = MinorFaults();
          kernels::ResetGemmFlops();
          params.ZeroGradients();
          if (sharded) {
            step.Forward(params, b.pointers, b.scene_pairs, train);
            if (train) step.Backward(&params, [&](int s) { return loss_of(step.outputs(s)); });
          } else {
            tape.Reset();
            NetOutputs<float> out = net.Forward(params, b.batch, b.pairs, &tape);
            if (train) {
              for (const ShardLoss<float>& l : loss_of(out)) tape.Backward(l.loss, l.mask);
            }
          }
          const double dt = Seconds(std::chrono::steady_clock::now() - t0);
          if (step_index + 1 == flags.warmup) tape.ClearProfile();
          if (step_index >= flags.warmup) {
            times.push_back(dt);
            cpu_times.push_back(CpuSeconds() - c0);
            flops = static_cast<double>(kernels::GemmFlops());
            gemm_thread_s += kernels::GemmThreadSeconds();
            rounding_thread_s += kernels::RoundingThreadSeconds();
            faults += MinorFaults() - f0;
            if (sharded) {
              shard_seconds.resize(step.shard_seconds().size());
              for (size_t i = 0; i < shard_seconds.size(); ++i)
                shard_seconds[i] += step.shard_seconds()[i];
            }
          }
        }
        const double step_s = Median(times);
        const TapeMemory mem = tape.memory();
        // The last step's gradients, to the bit: a change that must not move
        // any result (e.g. rounding an operand once instead of per product)
        // keeps this hash.
        uint64_t gradient_hash = 1469598103934665603ull;  // FNV-1a
        const auto* bytes = reinterpret_cast<const unsigned char*>(params.gradients());
        for (size_t i = 0; i < sizeof(float) * static_cast<size_t>(params.size()); ++i) {
          gradient_hash = (gradient_hash ^ bytes[i]) * 1099511628211ull;
        }
        const double peak_mb = (sharded ? step.peak_bytes() : mem.peak_bytes) / 1048576.0;
        std::printf(
            "ssli mode=%s precision=%s parallel=%s threads=%d shards=%d batch=%d scale=%d "
            "actors=%d "
            "nodes=%d "
            "edges=%d "
            "pretext=%d step_ms=%.1f min_step_ms=%.1f cpu_ms=%.1f scenes_per_s=%.2f "
            "gemm_gflop_per_step=%.2f gemm_gflop_per_s=%.1f tape_peak_mb=%.1f rss_peak_mb=%.1f "
            "page_faults_per_step=%ld gemm_thread_ms=%.1f rounding_thread_ms=%.1f "
            "gradient_fnv=%016llx\n",
            mode.c_str(), PrecisionName(flags.precision), parallel.c_str(), threads,
            sharded ? shards : 1, b.batch.num_scenes(), scale, b.batch.num_actors(),
            b.batch.graph.num_nodes(), edges, flags.pretext ? 1 : 0, 1e3 * step_s,
            1e3 * *std::min_element(times.begin(), times.end()), 1e3 * Median(cpu_times),
            b.batch.num_scenes() / step_s, flops / 1e9, flops / 1e9 / step_s, peak_mb, PeakRssMb(),
            faults / flags.steps, 1e3 * gemm_thread_s / flags.steps,
            1e3 * rounding_thread_s / flags.steps,
            train ? static_cast<unsigned long long>(gradient_hash) : 0ull);
        if (sharded) {
          std::printf("ssli shards mode=%s threads=%d shard_cpu_ms=", mode.c_str(), threads);
          for (double s : shard_seconds) std::printf("%.1f,", 1e3 * s / flags.steps);
          std::printf("\n");
        }
        if (flags.profile && !sharded) {
          const TapeProfile& p = tape.profile();
          for (int blk = 0; blk <= kNumNetBlocks; ++blk) {
            const double fs = p.forward_seconds[blk] / flags.steps;
            const double bs = p.backward_seconds[blk] / flags.steps;
            if (fs + bs == 0) continue;
            std::printf(
                "ssli profile mode=%s threads=%d block=%s forward_cpu_ms=%.1f backward_cpu_ms=%.1f "
                "forward_gflop=%.2f backward_gflop=%.2f value_mb=%.1f adjoint_mb=%.1f\n",
                mode.c_str(), threads,
                blk == 0 ? "none" : NetBlockName(static_cast<NetBlock>(blk - 1)), 1e3 * fs,
                1e3 * bs, p.forward_flops[blk] / 1e9 / flags.steps,
                p.backward_flops[blk] / 1e9 / flags.steps,
                p.value_bytes[blk] / 1048576.0 / flags.steps,
                p.adjoint_bytes[blk] / 1048576.0 / flags.steps);
          }
        }
        std::fflush(stdout);
      }
    }
  }
}

int Main(int argc, char** argv) {
  Flags flags;
  if (!ParseFlags(argc, argv, &flags)) return 2;
  std::string error;
  if (!UsePrecision(flags.precision, &error)) {
    std::fprintf(stderr, "nets_train_bench: --precision: %s\n", error.c_str());
    return 2;
  }
  std::printf("ssli isa=\"%s\" params=%lld\n", DescribeIsa().c_str(),
              static_cast<long long>(SsliNet(NetConfig{}).layout().size()));
  {
    NetConfig config;
    if (flags.pretext) config.pretext = {true, true, true, true};
    std::istringstream summary(SsliNet(config).layout().Summary());
    for (std::string line; std::getline(summary, line);)
      std::printf("ssli parameters %s\n", line.c_str());
  }
  std::printf("ssli cpu_parallelism=%.2f\n", CpuParallelism());
  if (flags.gemm_rate) {
    // A 128-wide layer on a whole batch, and one 512-row chunk of LaneConv's
    // 12-relation product (the bulk of MapNet's work).
    for (GemmShape shape : {GemmShape{19200, 128, 128}, GemmShape{512, 128, 1536}}) {
      for (int threads : flags.threads) {
        for (bool sharded : {false, true}) {
          if (sharded && threads == 1) continue;
          std::printf(
              "ssli gemm precision=%s m=%d n=%d k=%d parallel=%s threads=%d gflop_per_s=%.1f\n",
              PrecisionName(flags.precision), shape.m, shape.n, shape.k,
              sharded ? "shards" : "intra", threads, GemmRate(threads, sharded, shape));
        }
      }
    }
  }
  for (int scale : flags.scales) {
    Batch b;
    if (!LoadScenes(flags, scale, &b, &error)) {
      std::fprintf(stderr, "nets_train_bench: %s\n", error.c_str());
      return 1;
    }
    if (!flags.export_batch.empty()) {
      std::vector<const io::SceneTensors*> ptrs;
      for (const io::SceneTensors& s : b.scenes) ptrs.push_back(&s);
      std::string path = flags.export_batch;
      if (flags.scales.size() > 1) path += "." + std::to_string(scale);
      if (!WriteBatchFile(path, ptrs, b.local_pairs, &error)) {
        std::fprintf(stderr, "nets_train_bench: %s\n", error.c_str());
        return 1;
      }
    }
    if (flags.steps > 0 && !flags.modes.empty()) Run(flags, scale, b);
  }
  return 0;
}

}  // namespace
}  // namespace ssli::nets::bench

int main(int argc, char** argv) {
  FLAGS_logtostderr = true;
  google::InitGoogleLogging(argv[0]);
  return ssli::nets::bench::Main(argc, argv);
}
