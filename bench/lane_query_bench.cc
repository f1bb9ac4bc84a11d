// Speed of the vector-map spatial index and XML reader (SPEC §1) on a
// city-sized map: 10^4 lanes, 10-40 m polylines over 5 km x 5 km.
//
//   lane_query_bench --benchmark_filter=LanesInBox
//
// BM_LanesInBox200m is the per-scene query (a 200 m x 200 m box, as for the
// [-100,100]^2 lane graph); BM_LanesInBoxBruteForce200m scans every lane box
// for the same boxes, as the reference the index must beat.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <glog/logging.h>

#include "bench/random_city_map.h"
#include "io/vector_map.h"

namespace ssli {
namespace {

constexpr int kNumLanes = 10000;
constexpr double kCitySize = 5000.0;
constexpr double kQueryHalfSize = 100.0;

io::VectorMap RandomCityMap(int num_lanes, uint64_t seed) {
  return bench::RandomCityMap(num_lanes, kCitySize, seed);
}

const io::VectorMap& UnindexedCity() {
  static const io::VectorMap* map = new io::VectorMap(RandomCityMap(kNumLanes, 1));
  return *map;
}

const io::VectorMap& IndexedCity() {
  static const io::VectorMap* map = [] {
    auto* m = new io::VectorMap(RandomCityMap(kNumLanes, 1));
    m->BuildIndex();
    return m;
  }();
  return *map;
}

std::vector<io::Box2d> QueryBoxes() {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> center(kQueryHalfSize, kCitySize - kQueryHalfSize);
  std::vector<io::Box2d> boxes;
  for (int i = 0; i < 1024; ++i) {
    const Eigen::Vector2d c(center(rng), center(rng));
    const Eigen::Vector2d half(kQueryHalfSize, kQueryHalfSize);
    boxes.push_back(io::Box2d{c - half, c + half});
  }
  return boxes;
}

void BM_LanesInBox200m(benchmark::State& state) {
  const io::VectorMap& map = IndexedCity();
  const std::vector<io::Box2d> boxes = QueryBoxes();
  std::vector<int> hits;
  size_t q = 0, total = 0;
  for (auto _ : state) {
    map.LanesInBox(boxes[q++ % boxes.size()], &hits);
    total += hits.size();
    benchmark::DoNotOptimize(hits.data());
  }
  state.counters["lanes_per_query"] =
      benchmark::Counter(static_cast<double>(total) / state.iterations());
}
BENCHMARK(BM_LanesInBox200m);

void BM_LanesInBoxBruteForce200m(benchmark::State& state) {
  const io::VectorMap& map = IndexedCity();
  const std::vector<io::Box2d> boxes = QueryBoxes();
  // Precomputed lane boxes: the scan alone, not the box computation.
  std::vector<io::Box2d> lane_boxes;
  for (const io::Lane& lane : map.lanes()) {
    io::Box2d b{lane.centerline[0], lane.centerline[0]};
    for (const Eigen::Vector2d& p : lane.centerline) {
      b.min = b.min.cwiseMin(p);
      b.max = b.max.cwiseMax(p);
    }
    lane_boxes.push_back(b);
  }
  std::vector<int> hits;
  size_t q = 0;
  for (auto _ : state) {
    const io::Box2d& box = boxes[q++ % boxes.size()];
    hits.clear();
    for (int i = 0; i < static_cast<int>(lane_boxes.size()); ++i)
      if (box.Intersects(lane_boxes[i])) hits.push_back(i);
    benchmark::DoNotOptimize(hits.data());
  }
}
BENCHMARK(BM_LanesInBoxBruteForce200m);

void BM_BuildIndex(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    io::VectorMap map = UnindexedCity();  // a copy without an index
    state.ResumeTiming();
    map.BuildIndex();
    benchmark::DoNotOptimize(&map);
    state.PauseTiming();
    map = io::VectorMap();  // free outside the timed region
    state.ResumeTiming();
  }
  state.SetItemsProcessed(state.iterations() * kNumLanes);
}
BENCHMARK(BM_BuildIndex)->Unit(benchmark::kMillisecond);

// Temporary XML file of the city map, removed at exit.
const std::string& CityXmlPath() {
  static const std::string* path = [] {
    auto* p = new std::string((std::filesystem::temp_directory_path() /
                               ("ssli_lane_query_bench_" + std::to_string(::getpid()) + ".xml"))
                                  .string());
    std::string error;
    CHECK(io::WriteVectorMapXml(UnindexedCity(), *p, &error)) << error;
    std::atexit([] { std::filesystem::remove(CityXmlPath()); });
    return p;
  }();
  return *path;
}

void BM_ReadVectorMapXml(benchmark::State& state) {
  const std::string& path = CityXmlPath();
  std::string error;
  for (auto _ : state) {
    io::VectorMap map;
    CHECK(io::ReadVectorMapXml(path, &map, &error)) << error;
    benchmark::DoNotOptimize(&map);
  }
  state.SetBytesProcessed(state.iterations() *
                          static_cast<int64_t>(std::filesystem::file_size(path)));
  state.SetItemsProcessed(state.iterations() * kNumLanes);
}
BENCHMARK(BM_ReadVectorMapXml)->Unit(benchmark::kMillisecond);

void BM_WriteVectorMapXml(benchmark::State& state) {
  const io::VectorMap& map = UnindexedCity();
  const std::string path = CityXmlPath() + ".write";
  std::string error;
  for (auto _ : state) CHECK(io::WriteVectorMapXml(map, path, &error)) << error;
  std::filesystem::remove(path);
  state.SetItemsProcessed(state.iterations() * kNumLanes);
}
BENCHMARK(BM_WriteVectorMapXml)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ssli

BENCHMARK_MAIN();
