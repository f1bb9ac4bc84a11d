// The five real Argoverse v1.1 sample files, labeled map-free, against the
// values of an independent labeler: tests/interact/argoverse_reference.py
// (plain Python written from the SPEC text, its smoother solved by IRLS
// rather than Ceres). Regenerate the table with
//   python3 tests/interact/argoverse_reference.py tests/data/argoverse_sample/data/*.csv
// Rows are the SPEC §2 candidates in file order: the TRACK_ID's last
// group, d_Tj, its steps t1 / t2, oncoming, kept, RG (-1: masked), CD, DM,
// TI (-1: not labeled, i.e. not kept).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "interact/pair_table.h"
#include "interact/scene_labels.h"
#include "io/argoverse_csv.h"

namespace ssli::interact {
namespace {

struct ExpectedCandidate {
  const char* id_suffix;
  double d_min;
  int t1, t2;
  int oncoming, kept;
  double rg;
  int cd, dm, ti;
};

struct ExpectedScene {
  const char* name;
  Intent intent;
  double dpsi_deg;
  double moved;
  std::vector<ExpectedCandidate> candidates;
};

const std::vector<ExpectedScene>& Reference() {
  // clang-format off
  static const std::vector<ExpectedScene> scenes = {
    {"2645", Intent::kRightTurn, -52.996554236, 26.058366042,
     {
      {"000000000000", 20.1475119263, 1, 1, 0, 0, 28.5798537861, -1, -1, -1},
      {"000000023463", 68.5398061903, 1, 2, 0, 0, 74.5966174086, -1, -1, -1},
      {"000000023476", 50.7695855826, 1, 22, 0, 0, 56.6909625916, -1, -1, -1},
      {"000000023475", 78.3692454869, 1, 9, 0, 0, 87.5608158988, -1, -1, -1},
      {"000000023464", 75.6011185037, 1, 22, 0, 0, 82.7081632593, -1, -1, -1},
      {"000000023366", 55.4792013273, 1, 1, 0, 0, -1, -1, -1, -1},
      {"000000023211", 20.8817838568, 1, 29, 0, 0, 31.5503922168, -1, -1, -1},
      {"000000023356", 43.7169335191, 1, 12, 0, 0, 49.9171868717, -1, -1, -1},
      {"000000023466", 22.9114059650, 1, 30, 0, 0, 34.2336954739, -1, -1, -1},
      {"000000023457", 21.6812273731, 1, 30, 0, 0, 33.4155844633, -1, -1, -1},
      {"000000023430", 28.6712004219, 1, 19, 0, 0, 35.1773371901, -1, -1, -1},
     }},
    {"3700", Intent::kStraight, 0.484628376, 22.121358807,
     {
      {"000000000000", 11.1890827533, 1, 30, 0, 0, 24.9120248956, -1, -1, -1},
      {"000000014364", 35.6363460755, 1, 29, 0, 0, 46.3665799331, -1, -1, -1},
      {"000000014617", 30.8911372544, 1, 24, 0, 0, 41.5230289961, -1, -1, -1},
      {"000000014669", 29.4245867701, 1, 29, 0, 0, 41.1535382059, -1, -1, -1},
      {"000000014661", 0.5936230595, 6, 29, 0, 1, 12.9588247446, 1, 0, 1},
      {"000000014762", 21.9941901737, 1, 30, 0, 0, 35.7499933668, -1, -1, -1},
      {"000000014787", 8.7914608839, 27, 10, 0, 0, -1, -1, -1, -1},
      {"000000014723", 86.1343793114, 1, 25, 0, 0, 96.7163533575, -1, -1, -1},
      {"000000014708", 9.7748347447, 1, 30, 0, 0, 24.0410865543, -1, -1, -1},
      {"000000014685", 46.7367000202, 1, 17, 0, 0, 58.0655584569, -1, -1, -1},
      {"000000014692", 20.9212315007, 1, 30, 0, 0, 33.6472866096, -1, -1, -1},
      {"000000014691", 41.0393964460, 1, 3, 0, 0, -1, -1, -1, -1},
      {"000000014676", 34.6527603961, 1, 27, 0, 0, 45.0689313354, -1, -1, -1},
      {"000000014686", 41.8833368986, 1, 25, 0, 0, 52.5812708934, -1, -1, -1},
      {"000000014684", 5.0466759090, 1, 2, 0, 0, 9.0681733147, -1, -1, -1},
     }},
    {"3828", Intent::kLaneChange, 5.210126519, 64.627464477,
     {
      {"000000000000", 3.2101294472, 17, 1, 0, 1, 15.9402634551, 2, 1, 4},
      {"000000051802", 7.0964496472, 30, 1, 0, 0, 20.3357668174, -1, -1, -1},
      {"000000051701", 6.7523613646, 24, 11, 0, 0, 10.2269694606, -1, -1, -1},
      {"000000051608", 2.8488159691, 8, 2, 0, 1, 3.5300768720, 0, 1, 0},
      {"000000051632", 6.5940325704, 13, 25, 0, 0, 13.1915268409, -1, -1, -1},
      {"000000051629", 6.7153983373, 7, 16, 0, 0, 20.3132471830, -1, -1, -1},
      {"000000051771", 6.8483860285, 17, 27, 0, 0, 8.8756389566, -1, -1, -1},
      {"000000051571", 3.3633852032, 23, 1, 0, 1, 25.0235995964, 3, 1, 4},
      {"000000051405", 37.2625858563, 30, 1, 0, 0, 77.4194426544, -1, -1, -1},
      {"000000050495", 18.2400277124, 30, 1, 0, 0, 60.5987242680, -1, -1, -1},
      {"000000051812", 7.0326552098, 28, 2, 0, 0, 15.5817668339, -1, -1, -1},
      {"000000051862", 17.0169021444, 30, 9, 0, 0, 33.7691596321, -1, -1, -1},
      {"000000051867", 17.0951137961, 1, 1, 0, 0, -1, -1, -1, -1},
      {"000000051876", 40.9038414784, 1, 16, 0, 0, 68.1169668844, -1, -1, -1},
     }},
    {"3861", Intent::kStraight, -0.902545631, 69.756137620,
     {
      {"000000000000", 1.6742280969, 13, 1, 0, 1, 10.9476141830, 1, 1, 0},
      {"000000043093", 0.3854192056, 1, 4, 0, 1, 3.1656456234, 0, 0, 1},
     }},
    {"4791", Intent::kStraight, -6.941098418, 53.393807325,
     {
      {"000000000000", 49.3650340634, 1, 2, 0, 0, 64.2793415389, -1, -1, -1},
      {"000000007735", 61.3462187142, 1, 26, 0, 0, 71.6717923269, -1, -1, -1},
      {"000000007615", 89.9218649932, 1, 6, 0, 0, 96.2208162186, -1, -1, -1},
      {"000000007603", 81.5627929063, 1, 27, 0, 0, 91.1264190675, -1, -1, -1},
      {"000000008114", 22.5390055889, 30, 4, 0, 0, -1, -1, -1, -1},
      {"000000008207", 71.3402328038, 1, 1, 0, 0, 105.3916818604, -1, -1, -1},
      {"000000008184", 29.4228566088, 1, 15, 0, 0, -1, -1, -1, -1},
      {"000000008183", 28.9975002800, 7, 12, 0, 0, -1, -1, -1, -1},
      {"000000008265", 20.8675512781, 1, 30, 0, 0, 54.5634245503, -1, -1, -1},
      {"000000008271", 29.7363134312, 1, 24, 0, 0, 50.4924694307, -1, -1, -1},
      {"000000008267", 3.7139590743, 3, 4, 0, 1, 6.7209519163, 0, 0, 4},
     }},
  };
  // clang-format on
  return scenes;
}

std::string SampleFile(const std::string& name) {
  return std::string(SSLI_TEST_DATA_DIR) + "/argoverse_sample/data/" + name + ".csv";
}

TEST(ArgoverseSampleTest, MapFreeLabelsMatchTheIndependentLabeler) {
  LabelOptions options;
  options.exact_far_distances = true;
  int kept = 0;
  for (const ExpectedScene& want : Reference()) {
    SCOPED_TRACE(want.name);
    io::Scene scene;
    std::string error;
    ASSERT_TRUE(io::ReadArgoverseCsv(SampleFile(want.name), &scene, &error)) << error;
    SceneLabels got;
    ASSERT_TRUE(LabelScene(scene, nullptr, options, &got, &error)) << error;
    EXPECT_EQ(got.intent, want.intent) << IntentName(got.intent);
    // Ceres and IRLS stop at slightly different points of the same minimum.
    EXPECT_NEAR(got.intent_evidence.dpsi_deg, want.dpsi_deg, 1e-4);
    EXPECT_NEAR(got.intent_evidence.moved, want.moved, 1e-6);
    ASSERT_EQ(got.candidates.size(), want.candidates.size());
    for (size_t k = 0; k < want.candidates.size(); ++k) {
      const ExpectedCandidate& w = want.candidates[k];
      const CandidateLabel& c = got.candidates[k];
      const std::string& id = scene.tracks[c.track_index].id;
      SCOPED_TRACE(id);
      EXPECT_EQ(id.substr(id.rfind('-') + 1), w.id_suffix);
      // Raw positions only: the same doubles in both labelers.
      EXPECT_NEAR(c.d_min, w.d_min, 1e-9);
      EXPECT_EQ(c.t1, w.t1);
      EXPECT_EQ(c.t2, w.t2);
      EXPECT_EQ(c.oncoming, w.oncoming == 1);
      EXPECT_EQ(c.kept, w.kept == 1);
      EXPECT_EQ(c.labels[PretextTask::kRangeGap].valid, w.rg >= 0);
      if (w.rg >= 0) {
        EXPECT_NEAR(c.labels[PretextTask::kRangeGap].value, w.rg, 1e-9);
      }
      EXPECT_EQ(c.labels[PretextTask::kClosestDistance].valid
                    ? c.labels[PretextTask::kClosestDistance].class_id()
                    : -1,
                w.cd);
      EXPECT_EQ(c.labels[PretextTask::kDirectionOfMovement].valid
                    ? c.labels[PretextTask::kDirectionOfMovement].class_id()
                    : -1,
                w.dm);
      EXPECT_EQ(c.labels[PretextTask::kTypeOfInteraction].valid
                    ? c.labels[PretextTask::kTypeOfInteraction].class_id()
                    : -1,
                w.ti);
      kept += c.kept;
    }
  }
  EXPECT_EQ(kept, 7);
}

TEST(ArgoverseSampleTest, PairTableRowsOfScene3861) {
  io::Scene scene;
  std::string error;
  ASSERT_TRUE(io::ReadArgoverseCsv(SampleFile("3861"), &scene, &error)) << error;
  LabelOptions options;
  options.exact_far_distances = true;
  SceneLabels labels;
  ASSERT_TRUE(LabelScene(scene, nullptr, options, &labels, &error)) << error;
  std::string csv = PairTableHeader();
  AppendPairRows(scene, labels, &csv);
  // The reference values above, rounded to 4 decimals.
  EXPECT_EQ(csv,
            "scene,target,other,d_min,oncoming,kept,intent,rg,cd,dm,ti\n"
            "3861,00000000-0000-0000-0000-000000042732,00000000-0000-0000-0000-000000000000,"
            "1.6742,0,1,Straight,10.9476,1,1,0\n"
            "3861,00000000-0000-0000-0000-000000042732,00000000-0000-0000-0000-000000043093,"
            "0.3854,0,1,Straight,3.1656,0,0,1\n");
}

}  // namespace
}  // namespace ssli::interact
