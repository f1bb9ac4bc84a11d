// SPEC §6 stop-gradient through the whole training objective
// (solver/net_objective.h) on the labeled real samples: (1) each pretext
// cost's gradient is exactly zero on every block other than A2A and its own
// head; (2) trained for N steps with one seed, the no-A2A and
// no-A2A + all-pretext variants end with bit-identical backbones; (3) the
// main cost's gradient is the same with and without the pretext terms.
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "solver/adam_solver.h"
#include "tests/solver/net_test_util.h"

namespace ssli::solver {
namespace {

using test::NetUnderTest;
using test::VariantConfig;

class NetStopGradientTest : public test::LabeledSamplesTest {};

const std::vector<int64_t> kAllScenes = {0, 1, 2, 3, 4};

bool AllZero(const std::vector<float>& v) {
  for (float x : v) {
    if (x != 0.0f) return false;
  }
  return true;
}

// Bitwise equality (so -0 and 0 differ, and NaNs compare by payload).
bool BitIdentical(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST_F(NetStopGradientTest, EachPretextCostReachesOnlyA2aAndItsHead) {
  NetUnderTest t(VariantConfig("baseline", "all"), &cache_, 11);
  const std::vector<std::string> names = t.objective->TermNames();
  ASSERT_EQ(names.size(), 6u);
  const char* heads[] = {"pretext_rg", "pretext_cd", "pretext_dm", "pretext_ti"};
  for (int task = 0; task < 4; ++task) {
    std::vector<bool> only(names.size(), false);
    only[2 + task] = true;
    std::vector<float> gradient(t.objective->NumParameters());
    ObjectiveEvaluation ev;
    ASSERT_TRUE(
        t.objective->EvaluateTerms(kAllScenes, t.params.values(), only, &ev, gradient.data()));
    ASSERT_GT(ev.terms[2 + task], 0.0) << names[2 + task];
    for (const ParameterBlockRange& b : t.objective->ParameterBlocks()) {
      const std::vector<float> g = t.Block(gradient, b.name);
      if (b.name == "a2a" || b.name == heads[task]) {
        EXPECT_FALSE(AllZero(g)) << names[2 + task] << " on " << b.name;
      } else {
        EXPECT_TRUE(AllZero(g)) << names[2 + task] << " reached " << b.name;
      }
    }
  }
}

// Adam for `steps` steps of 2 scenes from one seed; returns the parameters.
std::vector<float> Train(NetUnderTest* t, int steps, uint64_t seed, TrainingSummary* summary) {
  AdamOptions options;
  options.batch_size = 2;
  options.max_epochs = 100;
  options.max_iterations = steps;
  options.seed = seed;
  AdamState state;
  std::vector<float> params = t->Values();
  SolveAdam(options, t->objective.get(), params.data(), &state, summary);
  EXPECT_EQ(summary->termination_type, TerminationType::kCompleted) << summary->message;
  EXPECT_EQ(summary->num_accepted, steps);
  return params;
}

TEST_F(NetStopGradientTest, NoA2aVariantsEndWithBitIdenticalBackbones) {
  NetUnderTest plain(VariantConfig("no_a2a", "none"), &cache_, 21);
  NetUnderTest pretext(VariantConfig("no_a2a", "all"), &cache_, 21);
  TrainingSummary plain_summary, pretext_summary;
  const std::vector<float> a = Train(&plain, 8, 5, &plain_summary);
  const std::vector<float> b = Train(&pretext, 8, 5, &pretext_summary);
  // The pretext terms were trained (their heads moved, the totals differ)...
  EXPECT_NE(plain_summary.records.back().loss, pretext_summary.records.back().loss);
  for (const char* head : {"pretext_rg", "pretext_cd", "pretext_dm", "pretext_ti"}) {
    EXPECT_FALSE(BitIdentical(pretext.Block(b, head), pretext.Block(pretext.Values(), head)))
        << head;
  }
  // ... and the backbone is bit for bit the one trained without them.
  for (const char* block : {"actor_net", "map_net", "m2a", "header"}) {
    const std::vector<float> trained = plain.Block(a, block);
    EXPECT_TRUE(BitIdentical(trained, pretext.Block(b, block))) << block;
    if (std::string(block) != "map_net") {  // map-free samples: MapNet gets no gradient
      EXPECT_FALSE(BitIdentical(trained, plain.Block(plain.Values(), block))) << block;
    }
  }
  for (size_t i = 0; i < plain_summary.records.size(); ++i) {
    EXPECT_EQ(plain_summary.records[i].terms[0], pretext_summary.records[i].terms[0]) << i;
    EXPECT_EQ(plain_summary.records[i].terms[1], pretext_summary.records[i].terms[1]) << i;
  }
}

TEST_F(NetStopGradientTest, MainGradientIsTheSameWithAndWithoutPretextTerms) {
  NetUnderTest baseline(VariantConfig("baseline", "none"), &cache_, 31);
  NetUnderTest pretext(VariantConfig("baseline", "all"), &cache_, 31);
  const int64_t nb = baseline.objective->NumParameters(), np = pretext.objective->NumParameters();
  std::vector<float> g_baseline(nb), g_main(np), g_total(np);
  ObjectiveEvaluation e_baseline, e_main, e_total;
  ASSERT_TRUE(baseline.objective->Evaluate(kAllScenes, baseline.params.values(), &e_baseline,
                                           g_baseline.data()));
  const std::vector<bool> main_only = {true, true, false, false, false, false};
  ASSERT_TRUE(pretext.objective->EvaluateTerms(kAllScenes, pretext.params.values(), main_only,
                                               &e_main, g_main.data()));
  ASSERT_TRUE(
      pretext.objective->Evaluate(kAllScenes, pretext.params.values(), &e_total, g_total.data()));
  EXPECT_EQ(e_main.terms[0], e_baseline.terms[0]);
  EXPECT_EQ(e_main.terms[1], e_baseline.terms[1]);
  for (const char* block : {"actor_net", "map_net", "m2a", "a2a", "header"}) {
    const std::vector<float> reference = baseline.Block(g_baseline, block);
    // The main terms' gradient in the pretext net is the baseline's...
    EXPECT_TRUE(BitIdentical(pretext.Block(g_main, block), reference)) << block;
    // ... and the full gradient differs from it only on A2A.
    EXPECT_EQ(BitIdentical(pretext.Block(g_total, block), reference), std::string(block) != "a2a")
        << block;
  }
  for (const char* head : {"pretext_rg", "pretext_cd", "pretext_dm", "pretext_ti"}) {
    EXPECT_TRUE(AllZero(pretext.Block(g_main, head))) << head;
  }
}

}  // namespace
}  // namespace ssli::solver
