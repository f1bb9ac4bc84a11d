// Whole-city vector maps (SPEC §1): time and peak memory to read, index and
// query a synthetic map of 10^5 lane segments, ten times the 10^4 of
// lane_query_bench and more than a real Argoverse city map holds.
//
//   city_map_bench [--lanes=100000] [--city_size=15800] [--scenes=2000]
//
// The map is written to a temporary XML file; a fresh child process (this
// program again, --phase=read) then reads it, builds the spatial index and
// runs the per-scene query for `scenes` random 200 m x 200 m boxes: the
// lanes meeting the box (VectorMap::LanesInBox) and the whole SPEC §1 lane
// graph of a target frame at the box centre (BuildLaneGraph). The child's
// peak resident memory (VmHWM) is reported beside its resident memory
// before reading, so the map's own cost is their difference. The density
// of the default square (15.8 km for 10^5 lanes) is that of
// lane_query_bench's 10^4 lanes over 5 km.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <glog/logging.h>

#include "bench/random_city_map.h"
#include "io/lane_graph.h"
#include "io/vector_map.h"

namespace ssli {
namespace {

struct Flags {
  int lanes = 100000;
  double city_size = 15800.0;
  int scenes = 2000;
  std::string phase = "all";  // "all": write, then run the "read" phase in a child
  std::string xml;            // the read phase's input
};

bool ParseFlags(int argc, char** argv, Flags* flags) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* name) -> const char* {
      const std::string prefix = std::string("--") + name + "=";
      return arg.rfind(prefix, 0) == 0 ? argv[i] + prefix.size() : nullptr;
    };
    if (const char* v = value("lanes"))
      flags->lanes = std::atoi(v);
    else if (const char* v = value("city_size"))
      flags->city_size = std::atof(v);
    else if (const char* v = value("scenes"))
      flags->scenes = std::atoi(v);
    else if (const char* v = value("phase"))
      flags->phase = v;
    else if (const char* v = value("xml"))
      flags->xml = v;
    else {
      std::fprintf(stderr, "city_map_bench: unknown flag %s\n", argv[i]);
      return false;
    }
  }
  return flags->lanes > 0 && flags->city_size > 200 && flags->scenes > 0;
}

// A /proc/self/status field in MiB (VmRSS, VmHWM).
double StatusMiB(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string key = std::string(field) + ":";
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::atof(line.c_str() + key.size()) / 1024.0;
  return 0.0;
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// CPU seconds of this process: on a shared machine, wall time overstates the
// work by the share of the cores other processes take.
double CpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

int ReadPhase(const Flags& flags) {
  const double rss_before = StatusMiB("VmRSS");
  auto start = std::chrono::steady_clock::now();
  double cpu = CpuSeconds();
  io::VectorMap map;
  std::string error;
  CHECK(io::ReadVectorMapXml(flags.xml, &map, &error)) << error;
  const double read_s = SecondsSince(start), read_cpu = CpuSeconds() - cpu;
  const double hwm_read = StatusMiB("VmHWM");
  start = std::chrono::steady_clock::now();
  cpu = CpuSeconds();
  map.BuildIndex();
  const double index_s = SecondsSince(start), index_cpu = CpuSeconds() - cpu;

  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> center(100.0, flags.city_size - 100.0),
      heading(-M_PI, M_PI);
  std::vector<io::TargetFrame> frames;
  for (int i = 0; i < flags.scenes; ++i)
    frames.push_back(
        io::TargetFrame::FromOriginAndHeading({center(rng), center(rng)}, heading(rng)));
  std::vector<int> hits;
  long long lanes_hit = 0;
  start = std::chrono::steady_clock::now();
  cpu = CpuSeconds();
  for (const io::TargetFrame& f : frames) {
    const Eigen::Vector2d half(100.0, 100.0);
    map.LanesInBox(io::Box2d{f.origin - half, f.origin + half}, &hits);
    lanes_hit += static_cast<long long>(hits.size());
  }
  const double box_s = SecondsSince(start), box_cpu = CpuSeconds() - cpu;
  long long nodes = 0;
  io::LaneGraph graph;
  start = std::chrono::steady_clock::now();
  cpu = CpuSeconds();
  for (const io::TargetFrame& f : frames) {
    io::BuildLaneGraph(map, f, io::LaneGraphOptions{}, &graph);
    nodes += graph.num_nodes();
  }
  const double graph_s = SecondsSince(start), graph_cpu = CpuSeconds() - cpu;
  const double n = static_cast<double>(flags.scenes);
  std::printf("lanes %d, XML %.1f MB, %d scenes (200 m boxes)\n", map.NumLanes(),
              std::filesystem::file_size(flags.xml) / 1e6, flags.scenes);
  std::printf("  %-22s %12s %12s\n", "", "wall", "CPU");
  std::printf("  %-22s %9.1f ms %9.1f ms\n", "read XML", read_s * 1e3, read_cpu * 1e3);
  std::printf("  %-22s %9.1f ms %9.1f ms\n", "build spatial index", index_s * 1e3, index_cpu * 1e3);
  std::printf("  %-22s %9.2f us %9.2f us  (%.1f lanes)\n", "LanesInBox per scene", box_s / n * 1e6,
              box_cpu / n * 1e6, lanes_hit / n);
  std::printf("  %-22s %9.1f us %9.1f us  (%.0f nodes)\n", "lane graph per scene",
              graph_s / n * 1e6, graph_cpu / n * 1e6, nodes / n);
  std::printf(
      "  resident memory       %10.1f MiB before reading, peak %.1f after reading, "
      "%.1f in the end\n",
      rss_before, hwm_read, StatusMiB("VmHWM"));
  return 0;
}

int Main(int argc, char** argv) {
  Flags flags;
  if (!ParseFlags(argc, argv, &flags)) {
    std::fprintf(stderr, "usage: city_map_bench [--lanes=N] [--city_size=M] [--scenes=N]\n");
    return 2;
  }
  if (flags.phase == "read") return ReadPhase(flags);
  const std::string xml = (std::filesystem::temp_directory_path() /
                           ("ssli_city_map_bench_" + std::to_string(::getpid()) + ".xml"))
                              .string();
  {
    std::string error;
    CHECK(io::WriteVectorMapXml(bench::RandomCityMap(flags.lanes, flags.city_size, 1), xml, &error))
        << error;
  }
  const std::string command = std::string(argv[0]) + " --phase=read --xml=" + xml +
                              " --scenes=" + std::to_string(flags.scenes) +
                              " --city_size=" + std::to_string(flags.city_size);
  std::fflush(stdout);
  const int rc = std::system(command.c_str());
  std::filesystem::remove(xml);
  return rc == 0 ? 0 : 1;
}

}  // namespace
}  // namespace ssli

int main(int argc, char** argv) { return ssli::Main(argc, argv); }
