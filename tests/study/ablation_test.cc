// The ablation study's bookkeeping (study/ablation_plan.h), tables
// (study/ablation_tables.h) and learning curves (study/ablation_curve.h)
// on hand-made results files whose means, deviations and improvements are
// worked out by hand below.
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "study/ablation_curve.h"
#include "study/ablation_plan.h"
#include "study/ablation_tables.h"

namespace ssli::study {
namespace {

using Json = nlohmann::ordered_json;

AblationOptions Study() {
  AblationOptions o;
  o.train_cache = "train.cache";
  o.val_cache = "val.cache";
  o.out_dir = "study";
  return o;
}

TEST(AblationPlan, RunsAreSeedMajorInTableOrder) {
  AblationOptions o = Study();
  o.variants = {"dm", "baseline"};
  o.seeds = 2;
  std::string error;
  ASSERT_TRUE(o.IsValid(&error)) << error;
  const std::vector<AblationRun> runs = PlanRuns(o);
  ASSERT_EQ(runs.size(), 4u);
  // Table order, not the order given; seed 1 of every variant first.
  EXPECT_EQ(runs[0].key, "baseline.seed1");
  EXPECT_EQ(runs[1].key, "dm.seed1");
  EXPECT_EQ(runs[1].run_dir, "study/runs/dm/seed1");
  EXPECT_EQ(runs[2].key, "baseline.seed2");
  EXPECT_EQ(runs[3].result_path, "study/results/dm.seed2.json");
  EXPECT_EQ(PlanRuns(Study()).size(), 9u * 3u);  // every variant, 3 seeds
}

TEST(AblationPlan, RejectsUnknownOrRepeatedVariants) {
  AblationOptions o = Study();
  std::string error;
  o.variants = {"dm", "xx"};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("unknown variant 'xx'"), std::string::npos) << error;
  o.variants = {"dm", "dm"};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("twice"), std::string::npos) << error;
  o = Study();
  o.net_width = 30;
  EXPECT_FALSE(o.IsValid(&error));
}

TEST(AblationPlan, RunTrainingOptionsFollowTheBudget) {
  AblationOptions o = Study();
  AblationRun run;
  ASSERT_TRUE(FindAblationVariant("no_a2a_all", &run.variant));
  run.seed = 3;
  run.run_dir = "study/runs/no_a2a_all/seed3";
  solver::NetTrainingOptions t;
  std::string error;
  ASSERT_TRUE(MakeRunTrainingOptions(o, run, &t, /*train_scenes=*/20000, &error)) << error;
  EXPECT_FALSE(t.net.use_a2a);
  EXPECT_EQ(t.weights.enabled, (std::array<bool, 4>{true, true, true, true}));
  EXPECT_EQ(t.adam.seed, 3u);
  EXPECT_EQ(t.adam.max_iterations, 2000);
  EXPECT_EQ(t.adam.decay_at_iteration, 1778);   // round(2000 * 32 / 36)
  EXPECT_EQ(t.adam.max_epochs, 4);              // 625 batches of 32 per epoch
  EXPECT_EQ(t.validate_every_iterations, 400);  // 5 points
  EXPECT_EQ(t.validate_every_epochs, 0);
  EXPECT_EQ(t.threads, 1);
  EXPECT_EQ(t.run_dir, run.run_dir);
}

TEST(AblationPlan, LearnedWeightingVariantGetsItsBlock) {
  AblationRun run;
  ASSERT_TRUE(FindAblationVariant("all_learned", &run.variant));
  run.run_dir = "study/runs/all_learned/seed1";
  solver::NetTrainingOptions t;
  std::string error;
  ASSERT_TRUE(MakeRunTrainingOptions(Study(), run, &t, 100, &error)) << error;
  EXPECT_EQ(t.net.task_weighting, nets::TaskWeighting::kUncertainty);
  EXPECT_TRUE(t.net.use_a2a);
  EXPECT_EQ(t.weights.enabled, (std::array<bool, 4>{true, true, true, true}));
  EXPECT_EQ(t.adam.max_epochs, 500);  // 2000 steps of 4 batches per epoch (100 scenes)
}

TEST(AblationTables, SeedStatisticsAreMeanAndSampleDeviation) {
  const SeedStatistic s = SummarizeSeeds({1.0, 2.0, 4.0, NAN});
  EXPECT_EQ(s.n, 3);
  EXPECT_DOUBLE_EQ(s.mean, 7.0 / 3.0);
  EXPECT_NEAR(s.std, std::sqrt(7.0 / 3.0), 1e-12);  // (16 + 1 + 25) / 9 / 2
  const SeedStatistic one = SummarizeSeeds({2.5});
  EXPECT_DOUBLE_EQ(one.mean, 2.5);
  EXPECT_TRUE(std::isnan(one.std));
  EXPECT_EQ(SummarizeSeeds({}).n, 0);
}

Json Result(const std::string& variant, int seed, double fde6, double cam6,
            const std::string& hash = "00") {
  Json r;
  r["variant"] = variant;
  r["label"] = variant == "baseline" ? "Baseline" : "+ " + variant;
  r["a2a"] = variant.rfind("no_a2a", 0) == 0 ? "no" : "yes";
  r["pretext"] = variant == "baseline" || variant == "no_a2a" ? "none" : variant;
  r["seed"] = seed;
  r["val"]["curated"] = {
      {"minFDE_1", 2 * fde6}, {"minFDE_6", fde6}, {"MR_6", 0.25}, {"CAM_6", cam6}};
  r["val"]["i_minFDE_6_all"] = fde6 + 0.5;
  r["val"]["i_minFDE_6_strong"] = nullptr;  // absent figures show as "-"
  r["nonint"]["ni_minFDE_6"] = 1.0;
  r["backbone_fnv1a"] = hash;
  r["curve"] = Json::array({Json::array({100, fde6 + 1}), Json::array({200, fde6})});
  return r;
}

TEST(AblationTables, MeansImprovementsAndTheControl) {
  const std::vector<Json> results = {
      Result("no_a2a", 1, 2.2, 1.0, "ab"), Result("no_a2a_all", 1, 2.2, 1.0, "ab"),
      Result("baseline", 1, 1.9, 2.0),     Result("baseline", 2, 2.1, 2.0),
      Result("dm", 1, 1.7, 1.5),           Result("dm", 2, 1.9, 1.5)};
  const AblationTables t = MakeAblationTables(results);
  // Baseline mean 2.0; dm mean 1.8: 10 % better; no_a2a 2.2: 10 % worse.
  const Json& dm = t.table1["rows"][3];
  EXPECT_EQ(dm["variant"], "dm");
  EXPECT_NEAR(dm["minFDE_6"]["mean"].get<double>(), 1.8, 1e-12);
  EXPECT_NEAR(dm["minFDE_6"]["std"].get<double>(), std::sqrt(0.02), 1e-12);
  EXPECT_NEAR(dm["minFDE_6"]["improvement_pct"].get<double>(), 10.0, 1e-9);
  EXPECT_NEAR(dm["MR_6 %"]["mean"].get<double>(), 25.0, 1e-12);
  EXPECT_NEAR(t.table1["rows"][0]["minFDE_6"]["improvement_pct"].get<double>(), -10.0, 1e-9);
  EXPECT_NE(
      t.table1_markdown.find("| + dm | yes | dm | 2 | 3.600 ± 0.283 | 1.800 ± 0.141 | +10.0 % |"),
      std::string::npos)
      << t.table1_markdown;
  // Table II: CAM_6 1.5 vs 2.0 is +25 %; the missing strong figure is "-".
  EXPECT_NE(t.table2_markdown.find("| - | 1.000 ± 0.000 (+0.0 %) | 1.500 ± 0.000 (+25.0 %) |"),
            std::string::npos)
      << t.table2_markdown;
  EXPECT_TRUE(t.table2["rows"][3]["i-minFDE_6 strong"]["mean"].is_null());
  EXPECT_EQ(t.control["checked"], true);
  EXPECT_EQ(t.control["identical"], true);

  // Paired by seed: dm gains (1.9 - 1.7) / 1.9 = 10.526 % on seed 1 and
  // (2.1 - 1.9) / 2.1 = 9.524 % on seed 2: mean 10.025, std 0.709, 2 wins;
  // no_a2a has seed 1 only: (1.9 - 2.2) / 1.9 = -15.789 %, no win.
  ASSERT_EQ(t.paired["rows"].size(), 3u);  // every variant but the baseline
  const Json& dm_paired = t.paired["rows"][2];
  EXPECT_EQ(dm_paired["variant"], "dm");
  EXPECT_NEAR(dm_paired["minFDE_6"]["mean"].get<double>(), (20.0 / 1.9 + 20.0 / 2.1) / 2, 1e-9);
  EXPECT_NEAR(dm_paired["minFDE_6"]["std"].get<double>(),
              std::abs(20.0 / 1.9 - 20.0 / 2.1) / std::sqrt(2.0), 1e-9);
  EXPECT_EQ(dm_paired["minFDE_6"]["wins"], 2);
  EXPECT_EQ(dm_paired["minFDE_6"]["seeds"], Json::array({1, 2}));
  EXPECT_NEAR(t.paired["rows"][0]["minFDE_6"]["mean"].get<double>(), -30.0 / 1.9, 1e-9);
  EXPECT_EQ(t.paired["rows"][0]["minFDE_6"]["wins"], 0);
  // i-minFDE_6 all: 2.2 vs 2.4 and 2.4 vs 2.6; ni-minFDE_6 ties (no win).
  EXPECT_NE(
      t.paired_markdown.find("| + dm | yes | dm | 2 | +10.0 ± 0.7 % (2/2) | +8.0 ± 0.5 % (2/2) "
                             "| +0.0 ± 0.0 % (0/2) | +25.0 ± 0.0 % (2/2) |"),
      std::string::npos)
      << t.paired_markdown;
  EXPECT_TRUE(MakeAblationTables({results[4]}).paired_markdown.empty());  // no baseline

  std::vector<Json> differ = results;
  differ[1]["backbone_fnv1a"] = "cd";
  EXPECT_EQ(MakeAblationTables(differ).control["identical"], false);
  EXPECT_EQ(MakeAblationTables({results[2]}).control["checked"], false);
}

TEST(AblationCurve, MeanOverSeedsAtStepsEverySeedReached) {
  std::vector<Json> results = {Result("baseline", 1, 2.0, 1), Result("baseline", 2, 3.0, 1),
                               Result("dm", 1, 1.0, 1)};
  results[1]["curve"].push_back(Json::array({300, 2.5}));  // only seed 2 got to step 300
  const std::vector<PlotSeries> series = LearningCurves(results);
  ASSERT_EQ(series.size(), 2u);
  EXPECT_EQ(series[0].name, "Baseline");
  EXPECT_EQ(series[0].x, (std::vector<double>{100, 200}));
  EXPECT_EQ(series[0].y, (std::vector<double>{3.5, 2.5}));
  EXPECT_EQ(series[1].y, (std::vector<double>{2.0, 1.0}));
  EXPECT_NE(LearningCurveSvg(results).find("<svg"), std::string::npos);
}

}  // namespace
}  // namespace ssli::study
