// Preprocessing speed (SPEC §1): CSV read, target frame + actors + lane
// graph, and the Ceres track smoother, one thread. Scenes come from
// $SSLI_BENCH_SCENES (a directory of .csv, default: the SUMO test fixture)
// with maps from $SSLI_BENCH_MAPS (default: the fixture's maps/).
//
//   build/bench/preprocess_bench --benchmark_counters_tabular=true
// End-to-end throughput on both cores: `ssli cache --threads=2` prints scenes/s.
#include <cstdlib>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <glog/logging.h>

#include "io/argoverse_csv.h"
#include "io/cache_builder.h"
#include "io/map_catalog.h"
#include "io/preprocess.h"
#include "io/track_smoother.h"

namespace ssli {
namespace {

std::string EnvOr(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}

struct Corpus {
  std::vector<io::Scene> scenes;
  std::vector<std::string> paths;
  io::MapCatalog maps;
  Corpus() {
    const std::string fixture = std::string(SSLI_SOURCE_DIR) + "/tests/data/sumo_fixture";
    const std::string dir = EnvOr("SSLI_BENCH_SCENES", fixture + "/train");
    const std::string map_dir =
        EnvOr("SSLI_BENCH_MAPS", std::getenv("SSLI_BENCH_SCENES") ? "" : fixture + "/maps");
    std::string error;
    paths = io::ListSceneFiles(dir, &error);
    CHECK(!paths.empty()) << error;
    CHECK(maps.Open(map_dir, &error)) << error;
    for (const auto& p : paths) {
      io::Scene s;
      if (io::ReadArgoverseCsv(p, &s, &error)) scenes.push_back(std::move(s));
    }
    CHECK(!scenes.empty());
  }
};

Corpus& GetCorpus() {
  static Corpus corpus;
  return corpus;
}

void BM_ReadCsv(benchmark::State& state) {
  Corpus& c = GetCorpus();
  size_t i = 0;
  std::string error;
  for (auto _ : state) {
    io::Scene s;
    CHECK(io::ReadArgoverseCsv(c.paths[i++ % c.paths.size()], &s, &error)) << error;
    benchmark::DoNotOptimize(s);
  }
  state.counters["scenes/s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ReadCsv)->Unit(benchmark::kMicrosecond);

void BM_PreprocessWithMap(benchmark::State& state) {
  Corpus& c = GetCorpus();
  size_t i = 0, nodes = 0;
  std::string error;
  for (auto _ : state) {
    const io::Scene& s = c.scenes[i++ % c.scenes.size()];
    const io::VectorMap* map = nullptr;
    CHECK(c.maps.ForCity(s.city, &map, &error)) << error;
    io::SceneTensors t;
    CHECK(io::PreprocessScene(s, map, io::PreprocessOptions(), &t, &error)) << error;
    nodes += t.graph.num_nodes();
  }
  state.counters["scenes/s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
  state.counters["nodes/scene"] = double(nodes) / state.iterations();
}
BENCHMARK(BM_PreprocessWithMap)->Unit(benchmark::kMicrosecond);

void BM_SmoothTrack50Steps(benchmark::State& state) {
  Corpus& c = GetCorpus();
  size_t i = 0;
  for (auto _ : state) {
    const io::Scene& s = c.scenes[i++ % c.scenes.size()];
    io::SmoothedTrack st;
    CHECK(io::SmoothTrack(s.target(), s.timestamps, io::TrackSmootherOptions(), &st));
    benchmark::DoNotOptimize(st);
  }
  state.counters["tracks/s"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SmoothTrack50Steps)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ssli

BENCHMARK_MAIN();
