// LabeledBatch and ScanCache (solver/labeled_batch.h, cache_scan.h) on the
// labeled real samples, against the records and interaction sections read
// here directly.
#include "solver/labeled_batch.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "interact/interaction_section.h"
#include "solver/cache_scan.h"
#include "tests/solver/net_test_util.h"

namespace ssli::solver {
namespace {

class LabeledBatchTest : public test::LabeledSamplesTest {
 protected:
  io::CachedScene Record(int i) {
    io::CachedScene s;
    std::string error;
    EXPECT_TRUE(cache_.Read(i, &s, &error)) << error;
    return s;
  }
  interact::InteractionSection Section(int i) {
    interact::InteractionSection section;
    std::string error;
    EXPECT_TRUE(interact::DecodeInteractionSection(
        Record(i).sections.at(io::kSectionInteractionLabels), &section, &error))
        << error;
    return section;
  }
};

TEST_F(LabeledBatchTest, PairsAreTheTargetsKeptCandidatesInBatchRows) {
  LabeledBatch batch;
  std::string error;
  const std::vector<int64_t> records = {3, 0, 2};
  ASSERT_TRUE(batch.Read(cache_, records, /*with_pairs=*/true, &error)) << error;
  ASSERT_EQ(batch.num_scenes(), 3);
  std::vector<nets::ActorPair> expected;
  std::vector<double> expected_rg;
  int offset = 0;
  for (size_t s = 0; s < records.size(); ++s) {
    EXPECT_EQ(batch.record(s), records[s]);
    EXPECT_EQ(batch.scene(s).name, Record(records[s]).tensors.name);
    EXPECT_EQ(batch.target_row(s), offset);
    for (const interact::InteractionPair& p : Section(records[s]).pairs) {
      if (p.kept)
        expected.push_back({offset, offset + p.actor}),
            expected_rg.push_back(p.labels[interact::PretextTask::kRangeGap].value);
    }
    offset += Record(records[s]).tensors.num_actors();
  }
  EXPECT_EQ(batch.batch().num_actors(), offset);
  ASSERT_EQ(batch.pairs().size(), expected.size());
  ASSERT_EQ(expected.size(), 2u + 0u + 3u);  // 3861: 2, 2645: none, 3828: 3
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(batch.pairs()[i].target, expected[i].target);
    EXPECT_EQ(batch.pairs()[i].other, expected[i].other);
    EXPECT_EQ(batch.pair_labels()[i][interact::PretextTask::kRangeGap].value, expected_rg[i]);
  }
  // The truth is the batch's futures.
  const losses::FutureTruth truth = batch.Truth();
  EXPECT_EQ(truth.num_actors(), offset);
  EXPECT_EQ(truth.x(0, 29), batch.batch().future(0, 58));
  // Read again, without pairs: the batch is replaced.
  ASSERT_TRUE(batch.Read(cache_, std::vector<int64_t>{1}, false, &error)) << error;
  EXPECT_EQ(batch.num_scenes(), 1);
  EXPECT_TRUE(batch.pairs().empty());
}

TEST_F(LabeledBatchTest, UnlabeledScenesHaveNoPairs) {
  test::WritePlainCache(dir_ + "/plain.cache", {"3861"});
  io::DatasetCacheReader plain;
  std::string error;
  ASSERT_TRUE(plain.Open(dir_ + "/plain.cache", &error)) << error;
  LabeledBatch batch;
  EXPECT_TRUE(batch.Read(plain, std::vector<int64_t>{0}, false, &error)) << error;
  EXPECT_FALSE(batch.Read(plain, std::vector<int64_t>{0}, true, &error));
  EXPECT_NE(error.find("plain.cache: scene 0: '3861' has no interaction labels"), std::string::npos)
      << error;
  EXPECT_EQ(batch.num_scenes(), 0);
}

TEST_F(LabeledBatchTest, ScanCountsTheSet) {
  CacheScan scan;
  std::string error;
  ASSERT_TRUE(ScanCache(cache_, true, &scan, &error)) << error;
  CacheScan expected;
  for (int i = 0; i < cache_.size(); ++i) {
    const io::SceneTensors t = Record(i).tensors;
    ++expected.scenes;
    expected.actors += t.num_actors();
    for (int a = 0; a < t.num_actors(); ++a) {
      const bool future = t.future_valid.row(a).sum() > 0;
      expected.actors_with_future += future;
      if (a == 0) expected.targets_with_future += future;
    }
    int kept = 0;
    for (const interact::InteractionPair& p : Section(i).pairs) kept += p.kept;
    expected.interactive_scenes += kept > 0;
    expected.interacting_pairs += kept;
  }
  EXPECT_EQ(scan.scenes, 5);
  EXPECT_EQ(scan.actors, expected.actors);
  EXPECT_EQ(scan.actors_with_future, expected.actors_with_future);
  EXPECT_EQ(scan.targets_with_future, 5);
  EXPECT_EQ(scan.map_free_scenes, 5);
  EXPECT_EQ(scan.lane_nodes, 0);
  EXPECT_EQ(scan.interactive_scenes, expected.interactive_scenes);
  EXPECT_EQ(scan.interacting_pairs, expected.interacting_pairs);
  EXPECT_EQ(scan.interactive_scenes, 4);  // every sample but 2645
}

}  // namespace
}  // namespace ssli::solver
