// The A2A blocks' initialisation (docs/design.md §5): with the zero-init
// residual default a freshly initialised baseline computes exactly what its
// no-A2A variant computes with the same weights elsewhere, the branches still
// receive gradient through their zero scales, and LaneGCN's init does not
// have that property.
#include <algorithm>
#include <cmath>
#include <span>

#include <gtest/gtest.h>

#include "nets/ops_basic.h"
#include "nets/ssli_net.h"
#include "tests/nets/model_fixture.h"

namespace ssli::nets {
namespace {

NetConfig Baseline(A2aInit init) {
  NetConfig c = test::SmallConfig();
  c.pretext = {false, false, false, false};
  c.a2a_init = init;
  return c;
}

NetConfig NoA2a() {
  NetConfig c = Baseline(A2aInit::kLaneGcn);
  c.use_a2a = false;
  return c;
}

// The baseline's weights of every block but a2a, copied into a no-A2A net.
void CopyAllButA2a(const SsliNet& from_net, Parameters<float>* from, const SsliNet& to_net,
                   Parameters<float>* to) {
  ASSERT_EQ(from_net.layout().blocks().size(), to_net.layout().blocks().size());
  for (int b = 0; b < static_cast<int>(to_net.layout().blocks().size()); ++b) {
    if (b == kA2ABlock) continue;
    std::span<float> src = from->block_values(b);
    std::span<float> dst = to->block_values(b);
    ASSERT_EQ(src.size(), dst.size()) << NetBlockName(static_cast<NetBlock>(b));
    std::copy(src.begin(), src.end(), dst.begin());
  }
}

float LargestDifference(const Var<float>& a, const Var<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  float largest = 0;
  for (int64_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    largest = std::max(largest, std::abs(a.value()[i] - b.value()[i]));
  }
  return largest;
}

class A2aInitTest : public ::testing::Test {
 protected:
  A2aInitTest() {
    tb_.Add(test::SmallScene(3, 30, 81));
    tb_.Add(test::SmallScene(5, 30, 82));
    tb_.Collate();
  }

  // Largest |reg| and |cls| difference between a freshly initialised
  // baseline (seed 7) and the no-A2A net holding the same other weights.
  float LargestDifferenceFromNoA2a(A2aInit init) {
    SsliNet baseline(Baseline(init));
    SsliNet no_a2a(NoA2a());
    Parameters<float> pb(baseline.layout());
    Parameters<float> pn(no_a2a.layout());
    pb.Initialize(7);
    CopyAllButA2a(baseline, &pb, no_a2a, &pn);
    Tape<float> ta, tn;
    const NetOutputs<float> ob = baseline.Forward(pb, tb_.batch, tb_.pairs, &ta);
    const NetOutputs<float> on = no_a2a.Forward(pn, tb_.batch, tb_.pairs, &tn);
    return std::max(LargestDifference(ob.reg, on.reg), LargestDifference(ob.cls, on.cls));
  }

  test::TestBatch tb_;
};

TEST_F(A2aInitTest, ZeroResidualBaselineStartsAsItsNoA2aVariantExactly) {
  EXPECT_EQ(LargestDifferenceFromNoA2a(A2aInit::kZeroResidual), 0.0f);
}

TEST_F(A2aInitTest, LaneGcnInitChangesTheOutputsAtStepZero) {
  EXPECT_GT(LargestDifferenceFromNoA2a(A2aInit::kLaneGcn), 1e-3f);
}

TEST_F(A2aInitTest, ZeroScalesStillReceiveGradientAndOnlyTheyStartAtZero) {
  SsliNet net(Baseline(A2aInit::kZeroResidual));
  Parameters<float> p(net.layout());
  p.Initialize(7);
  int zero_scales = 0;
  for (const ParameterInfo& info : net.layout().parameters()) {
    if (info.name.rfind("a2a.", 0) != 0 || info.init != Init::kZeros) continue;
    if (info.name.find(".linear.norm.weight") != std::string::npos) ++zero_scales;
  }
  EXPECT_EQ(zero_scales, Baseline(A2aInit::kZeroResidual).a2a_blocks);
  Tape<float> tape;
  const NetOutputs<float> out = net.Forward(p, tb_.batch, tb_.pairs, &tape);
  tape.Backward(Add(Sum(out.reg), Sum(out.cls)));
  for (const ParameterInfo& info : net.layout().parameters()) {
    if (info.name.rfind("a2a.", 0) != 0 ||
        info.name.find(".linear.norm.weight") == std::string::npos)
      continue;
    const float* g = p.gradients() + info.offset;
    const float largest = std::abs(*std::max_element(
        g, g + info.size(), [](float a, float b) { return std::abs(a) < std::abs(b); }));
    EXPECT_GT(largest, 0.0f) << info.name;
  }
}

}  // namespace
}  // namespace ssli::nets
