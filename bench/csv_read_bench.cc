// Speed of the Argoverse CSV reader (io/argoverse_csv.h) on the five real
// sample files (tests/data/argoverse_sample/data, 18-107 KB each).
//
//   build-x/bench/csv_read_bench   # MB/s = bytes_per_second, files/s = items_per_second
//   build-x/bench/csv_read_bench --benchmark_filter=Parse
//
// BM_ReadArgoverseCsv includes opening and reading the file (page cache) and
// the side-file lookup; BM_ParseArgoverseCsv parses text already in memory.
// Arg = index of the file in kStems, or -1 for all five per iteration.
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "io/argoverse_csv.h"
#include "io/csv_text.h"

namespace ssli {
namespace {

const std::vector<std::string> kStems = {"2645", "3700", "3828", "3861", "4791"};

std::string SamplePath(const std::string& stem) {
  return std::string(SSLI_SOURCE_DIR) + "/tests/data/argoverse_sample/data/" + stem + ".csv";
}

// Files selected by the benchmark argument.
std::vector<std::string> SelectedPaths(int64_t arg) {
  if (arg < 0) {
    std::vector<std::string> paths;
    for (const std::string& stem : kStems) paths.push_back(SamplePath(stem));
    return paths;
  }
  return {SamplePath(kStems.at(arg))};
}

void SetRates(benchmark::State& state, size_t bytes_per_pass, size_t files_per_pass,
              const std::string& label) {
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes_per_pass));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * files_per_pass));
  state.SetLabel(label);
}

std::string Label(int64_t arg) { return arg < 0 ? "all 5 files" : kStems.at(arg) + ".csv"; }

void BM_ReadArgoverseCsv(benchmark::State& state) {
  const std::vector<std::string> paths = SelectedPaths(state.range(0));
  size_t bytes = 0;
  for (const std::string& path : paths) {
    std::string text, error;
    if (!io::ReadTextFile(path, &text, &error)) return state.SkipWithError(error.c_str());
    bytes += text.size();
  }
  io::Scene scene;
  std::string error;
  for (auto _ : state) {
    for (const std::string& path : paths) {
      if (!io::ReadArgoverseCsv(path, &scene, &error)) return state.SkipWithError(error.c_str());
      benchmark::DoNotOptimize(scene.tracks.data());
    }
  }
  SetRates(state, bytes, paths.size(), Label(state.range(0)));
}
BENCHMARK(BM_ReadArgoverseCsv)->DenseRange(-1, 4);

void BM_ParseArgoverseCsv(benchmark::State& state) {
  const std::vector<std::string> paths = SelectedPaths(state.range(0));
  std::vector<std::string> texts(paths.size());
  size_t bytes = 0;
  for (size_t i = 0; i < paths.size(); ++i) {
    std::string error;
    if (!io::ReadTextFile(paths[i], &texts[i], &error)) return state.SkipWithError(error.c_str());
    bytes += texts[i].size();
  }
  io::Scene scene;
  std::string error;
  for (auto _ : state) {
    for (size_t i = 0; i < texts.size(); ++i) {
      if (!io::ParseArgoverseCsv(texts[i], paths[i], &scene, &error)) {
        return state.SkipWithError(error.c_str());
      }
      benchmark::DoNotOptimize(scene.tracks.data());
    }
  }
  SetRates(state, bytes, paths.size(), Label(state.range(0)));
}
BENCHMARK(BM_ParseArgoverseCsv)->DenseRange(-1, 4);

}  // namespace
}  // namespace ssli

BENCHMARK_MAIN();
