// `ssli report` (study/run_report.h) on real training runs: the facts it
// states are those of the run's files (throughput recomputed here from
// train_log.jsonl), the pretext gradients are shown confined to A2A and
// the heads, the plots are well-formed SVG; broken inputs are errors with
// the file and line.
#include "study/run_report.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include "io/atomic_file.h"
#include "tests/solver/net_test_util.h"

namespace ssli::study {
namespace {

namespace fs = std::filesystem;

class RunReportTest : public solver::test::LabeledSamplesTest {
 protected:
  std::string Train(const std::string& name, const std::string& pretext) {
    solver::NetTrainingOptions o =
        solver::test::QuickTraining(cache_path_, dir_ + "/" + name, pretext);
    solver::NetTrainingResult result;
    std::string error;
    EXPECT_TRUE(solver::TrainNetwork(o, &result, &error)) << error;
    return o.run_dir;
  }
};

int Polylines(const std::string& svg_path) {
  std::string text, error;
  EXPECT_TRUE(io::ReadFileToString(svg_path, &text, &error)) << error;
  pugi::xml_document doc;
  EXPECT_TRUE(doc.load_string(text.c_str())) << svg_path;
  int n = 0;
  for (pugi::xml_node p : doc.child("svg").children("polyline")) n += static_cast<bool>(p);
  return n;
}

TEST_F(RunReportTest, ReportsWhatThePretextRunDid) {
  const std::string run = Train("rg", "rg");
  RunReport report;
  std::string error;
  ASSERT_TRUE(MakeRunReport(run, /*write_plots=*/true, &report, &error)) << error;
  const std::string& text = report.text;

  // Throughput by a second path: straight from the log.
  std::ifstream log(run + "/train_log.jsonl");
  double scenes = 0, seconds = 0;
  int lines = 0;
  for (std::string line; std::getline(log, line); ++lines) {
    const nlohmann::json j = nlohmann::json::parse(line);
    scenes += j["batch_size"].get<double>();
    seconds += j["time"]["iteration"].get<double>();
  }
  EXPECT_EQ(lines, 12);  // 4 epochs of 3 batches
  EXPECT_EQ(report.steps, 12);
  EXPECT_DOUBLE_EQ(report.scenes_per_second, scenes / seconds);
  EXPECT_EQ(report.max_pretext_norm_outside_a2a, 0.0);

  for (const char* needle :
       {"Options", "\"batch_size\":2", "COMPLETED", "completed 4 epochs (12 iterations)",
        "logged steps                 1 .. 12 (12 accepted, 0 rejected)", "range_gap",
        "trajectory_regression", "pretext gradients are confined to A2A", "data", "forward",
        "backward", "update", "validation", "checkpoints", "scenes/s"}) {
    EXPECT_NE(text.find(needle), std::string::npos) << needle << "\n" << text;
  }
  // One row per epoch in the cost table, each with its validation minFDE_6.
  std::istringstream in(text.substr(text.find("Cost per epoch")));
  std::string line;
  std::getline(in, line);
  std::getline(in, line);  // header
  for (int epoch = 0; epoch < 4; ++epoch) {
    ASSERT_TRUE(std::getline(in, line));
    std::istringstream row(line);
    int e, steps;
    row >> e >> steps;
    EXPECT_EQ(e, epoch);
    EXPECT_EQ(steps, 3);
    EXPECT_EQ(line.find(" - "), std::string::npos) << "epoch without validation: " << line;
  }

  ASSERT_EQ(report.plots.size(), 4u);
  EXPECT_EQ(Polylines(run + "/loss_curves.svg"), 4);     // total + 3 terms
  EXPECT_EQ(Polylines(run + "/gradient_norms.svg"), 5);  // map_net's norm is 0: not drawn on log y
  EXPECT_EQ(Polylines(run + "/pretext_gradient_norms.svg"), 2);  // a2a and pretext_rg
  EXPECT_EQ(Polylines(run + "/validation.svg"), 4);
}

TEST_F(RunReportTest, ABaselineRunHasNoPretextSection) {
  const std::string run = Train("baseline", "none");
  RunReport report;
  std::string error;
  ASSERT_TRUE(MakeRunReport(run, /*write_plots=*/false, &report, &error)) << error;
  EXPECT_EQ(report.max_pretext_norm_outside_a2a, -1.0);
  EXPECT_TRUE(report.plots.empty());
  EXPECT_FALSE(fs::exists(run + "/loss_curves.svg"));
  EXPECT_EQ(report.text.find("pretext mean"), std::string::npos) << report.text;
  EXPECT_EQ(report.text.find("confined"), std::string::npos) << report.text;
}

TEST_F(RunReportTest, BrokenRunDirectoriesAreErrors) {
  const std::string run = Train("run", "none");
  RunReport report;
  std::string error;
  // A torn last line (a crash mid-write) is skipped.
  std::string log;
  ASSERT_TRUE(io::ReadFileToString(run + "/train_log.jsonl", &log, &error));
  ASSERT_TRUE(io::WriteFileAtomically(run + "/train_log.jsonl", log + "{\"step\":13,\"ep", &error));
  ASSERT_TRUE(MakeRunReport(run, false, &report, &error)) << error;
  EXPECT_EQ(report.steps, 12);
  // A malformed line elsewhere is not.
  const size_t first_end = log.find('\n');
  ASSERT_TRUE(io::WriteFileAtomically(
      run + "/train_log.jsonl",
      log.substr(0, first_end + 1) + "garbage\n" + log.substr(first_end + 1), &error));
  EXPECT_FALSE(MakeRunReport(run, false, &report, &error));
  EXPECT_NE(error.find("train_log.jsonl:2: not a train_log record"), std::string::npos) << error;
  fs::remove(run + "/options.json");
  EXPECT_FALSE(MakeRunReport(run, false, &report, &error));
  EXPECT_NE(error.find("options.json"), std::string::npos) << error;
  EXPECT_FALSE(MakeRunReport(dir_ + "/nothing", false, &report, &error));
}

}  // namespace
}  // namespace ssli::study
