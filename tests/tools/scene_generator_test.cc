// End-to-end runs of the SUMO pipeline on a tiny network (a 2x2 signalised
// grid, ~50 simulated seconds and ~2 s of CPU per run).
#include "tools/scene_generator.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "io/argoverse_csv.h"
#include "io/atomic_file.h"
#include "io/vector_map.h"

namespace ssli::tools {
namespace fs = std::filesystem;
namespace {

bool SumoInstalled() {
  std::error_code ec;
  return fs::exists("/usr/bin/sumo", ec) && fs::exists("/usr/bin/netgenerate", ec) &&
         fs::exists(DefaultPython(), ec);
}

GenerateOptions TinyRun(const std::string& out, uint64_t seed) {
  GenerateOptions options;
  options.out_dir = out;
  options.split = "val";
  options.networks = {NetworkKind::kGrid};
  options.network.grid_junctions = 2;
  options.seed = seed;
  options.scenes = 4;
  options.jobs = 2;
  options.max_scenes_per_run = 2;  // two runs, in parallel
  options.warmup_seconds = 40.0;
  options.progress = false;
  options.overwrite = true;
  return options;
}

// Relative path -> contents of every regular file under `root`.
std::map<std::string, std::string> Files(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    std::string text, error;
    EXPECT_TRUE(io::ReadFileToString(entry.path().string(), &text, &error)) << error;
    files[fs::relative(entry.path(), root).string()] = text;
  }
  return files;
}

TEST(SceneGeneratorTest, SameSeedGivesIdenticalFilesAndScenesReadBack) {
  if (!SumoInstalled()) GTEST_SKIP() << "SUMO is not installed (scripts/setup)";
  const fs::path root = fs::path(::testing::TempDir()) / "ssli_generate_test";
  fs::remove_all(root);
  GenerateSummary first, second, other;
  std::string error;
  ASSERT_TRUE(GenerateScenes(TinyRun((root / "a").string(), 11), &first, &error)) << error;
  // Same seed, one job: the output must not depend on scheduling either.
  GenerateOptions serial = TinyRun((root / "b").string(), 11);
  serial.jobs = 1;
  ASSERT_TRUE(GenerateScenes(serial, &second, &error)) << error;
  // Another seed; only the first run (same quota as run 0 of "a").
  GenerateOptions reseeded = TinyRun((root / "c").string(), 12);
  reseeded.scenes = 2;
  ASSERT_TRUE(GenerateScenes(reseeded, &other, &error)) << error;
  EXPECT_EQ(first.scenes_written, 4);
  EXPECT_EQ(first.runs.size(), 2u);
  EXPECT_FALSE(fs::exists(root / "a" / ".work"));  // FCD and work files are cleaned up

  const auto a = Files(root / "a");
  const auto b = Files(root / "b");
  const auto c = Files(root / "c");
  // 4 scenes with side files, the index, the map and its lane mapping.
  ASSERT_EQ(a.size(), 11u);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, text] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(text == b.at(name)) << name << " differs between two runs with the same seed";
  }
  EXPECT_TRUE(a.at("val/1.csv") != c.at("val/1.csv")) << "another seed should give other scenes";
  EXPECT_TRUE(a.at("maps/SUMO_GRID.xml") == c.at("maps/SUMO_GRID.xml"))
      << "the map does not depend on the seed";

  io::VectorMap map;
  ASSERT_TRUE(io::ReadVectorMapXml((root / "a/maps/SUMO_GRID.xml").string(), &map, &error))
      << error;
  EXPECT_GT(map.NumLanes(), 100);
  for (int n = 1; n <= 4; ++n) {
    io::Scene scene;
    const std::string path = (root / "a/val" / (std::to_string(n) + ".csv")).string();
    ASSERT_TRUE(io::ReadArgoverseCsv(path, &scene, &error)) << error;
    EXPECT_EQ(scene.city, "SUMO_GRID");
    EXPECT_EQ(scene.target().NumValid(), io::kArgoverse1Horizon.total_steps()) << path;
    ASSERT_GE(scene.av_index, 0) << path;
    EXPECT_EQ(scene.tracks[scene.av_index].NumValid(), io::kArgoverse1Horizon.total_steps())
        << path;
    for (const io::Track& t : scene.tracks)
      EXPECT_NE(t.agent_class, io::AgentClass::kUnknown) << path;
  }
  fs::remove_all(root);
}

TEST(SceneGeneratorTest, DemandScaleDividesEveryPeriodAndIsChecked) {
  const DemandRates base = DefaultDemand(NetworkKind::kArterial);
  const DemandRates dense = ScaledDemand(base, 2.0);
  EXPECT_DOUBLE_EQ(dense.car_period, 0.5);  // 1.0 s for the arterial network
  EXPECT_DOUBLE_EQ(dense.truck_period, 5.0);
  EXPECT_DOUBLE_EQ(dense.bus_period, 15.0);
  EXPECT_DOUBLE_EQ(dense.bike_period, 6.0);
  EXPECT_DOUBLE_EQ(dense.pedestrian_period, 2.0);
  EXPECT_DOUBLE_EQ(dense.fringe_factor, base.fringe_factor);
  EXPECT_DOUBLE_EQ(dense.min_vehicle_trip, base.min_vehicle_trip);
  GenerateOptions options = TinyRun("/tmp/unused", 1);
  std::string error;
  options.demand_scale = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("--demand_scale"), std::string::npos) << error;
  options.demand_scale = 1.5;
  EXPECT_TRUE(options.IsValid(&error)) << error;
}

// The driver knobs (docs/design.md §9) reach SUMO's vType file, are recorded in
// the index, and change the traffic; unset, the index has no "driver" key.
TEST(SceneGeneratorTest, DriverKnobsReachSumoAndTheIndex) {
  if (!SumoInstalled()) GTEST_SKIP() << "SUMO is not installed (scripts/setup)";
  const fs::path root = fs::path(::testing::TempDir()) / "ssli_generate_driver_test";
  fs::remove_all(root);
  GenerateOptions plain = TinyRun((root / "plain").string(), 11);
  plain.scenes = 2;
  GenerateOptions late = TinyRun((root / "late").string(), 11);
  late.scenes = 2;
  late.keep_work = true;
  late.driver.imperfection = 0.9;
  late.driver.reaction_time = 1.0;
  GenerateSummary summary;
  std::string error;
  ASSERT_TRUE(GenerateScenes(plain, &summary, &error)) << error;
  ASSERT_TRUE(GenerateScenes(late, &summary, &error)) << error;

  // SUMO reads the vTypes that duarouter copied into the trip files.
  std::string car_trips, bike_trips;
  const fs::path work = root / "late/.work/val/grid-0";
  ASSERT_TRUE(io::ReadFileToString((work / "car.trips.xml").string(), &car_trips, &error)) << error;
  ASSERT_TRUE(io::ReadFileToString((work / "bike.trips.xml").string(), &bike_trips, &error))
      << error;
  EXPECT_NE(
      car_trips.find("<vType id=\"car\" length=\"4.60\" actionStepLength=\"1.00\" "
                     "vClass=\"passenger\" width=\"1.80\" maxSpeedLat=\"1.50\" sigma=\"0.9\"/>"),
      std::string::npos)
      << car_trips.substr(0, 600);
  EXPECT_EQ(bike_trips.find("actionStepLength"), std::string::npos);
  EXPECT_EQ(bike_trips.find("sigma"), std::string::npos);

  std::string plain_index, late_index;
  ASSERT_TRUE(
      io::ReadFileToString((root / "plain/val/scenes.json").string(), &plain_index, &error));
  ASSERT_TRUE(io::ReadFileToString((root / "late/val/scenes.json").string(), &late_index, &error));
  EXPECT_EQ(plain_index.find("\"driver\""), std::string::npos);
  EXPECT_NE(
      late_index.find("\"driver\": {\n  \"imperfection\": 0.9,\n  \"reaction_time_s\": 1.0\n }"),
      std::string::npos)
      << late_index.substr(0, 400);
  EXPECT_TRUE(Files(root / "plain/val").at("1.csv") != Files(root / "late/val").at("1.csv"))
      << "drivers who react a second late should drive other traffic";
  fs::remove_all(root);
}

TEST(SceneGeneratorTest, RefusesANonEmptySplitWithoutOverwrite) {
  const fs::path root = fs::path(::testing::TempDir()) / "ssli_generate_refuse";
  fs::remove_all(root);
  fs::create_directories(root / "val");
  std::ofstream(root / "val" / "old.csv") << "keep me\n";
  GenerateOptions options = TinyRun(root.string(), 1);
  options.overwrite = false;
  GenerateSummary summary;
  std::string error;
  EXPECT_FALSE(GenerateScenes(options, &summary, &error));
  EXPECT_EQ(error,
            (root / "val").string() + ": exists and is not empty (remove it or pass --overwrite)");
  EXPECT_TRUE(fs::exists(root / "val" / "old.csv"));
  fs::remove_all(root);
}

TEST(SceneGeneratorTest, AFailedOverwriteKeepsThePreviousSplitWhole) {
  // The split is published whole at the end (io/atomic_directory.h): a run
  // that fails (here: SUMO's tools are not where SUMO_HOME says) leaves the
  // previous split as it was and no staged directory behind.
  if (!SumoInstalled()) GTEST_SKIP() << "SUMO not installed";
  const fs::path root = fs::path(::testing::TempDir()) /
                        ("ssli_generate_failed_overwrite." + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "val");
  std::ofstream(root / "val" / "old.csv") << "keep me\n";
  GenerateOptions options = TinyRun(root.string(), 1);
  options.sumo_home = (root / "no_sumo_home").string();
  GenerateSummary summary;
  std::string error;
  EXPECT_FALSE(GenerateScenes(options, &summary, &error));
  EXPECT_FALSE(error.empty());
  EXPECT_TRUE(fs::exists(root / "val" / "old.csv"));
  EXPECT_EQ(std::distance(fs::directory_iterator(root / "val"), fs::directory_iterator()), 1);
  for (const fs::directory_entry& e : fs::directory_iterator(root))
    EXPECT_EQ(e.path().filename().string().find("val.tmp."), std::string::npos) << e.path();
  fs::remove_all(root);
}

}  // namespace
}  // namespace ssli::tools
