// When a parameter's gradient is final in a sweep (nets/tape.h): once the
// observed sweep has run every step recorded after the parameter's first
// leaf, no later step changes that gradient. The overlapped gradient sum
// (solver/overlapped_gradient_sum.h) sends a bucket at that point.
#include <algorithm>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "nets/ops_basic.h"
#include "nets/parameters.h"
#include "nets/ssli_net.h"
#include "nets/tape.h"
#include "tests/nets/model_fixture.h"

namespace ssli::nets {
namespace {

// Sweeps `loss` with an observer that copies each parameter's gradient the
// first time the sweep reports it final; returns how many parameters were
// final before the sweep ended, and checks every copy against the end.
int CheckFinalGradients(const NetConfig& config, bool main_loss) {
  SsliNet net(config);
  Parameters<float> params(net.layout());
  params.Initialize(5);
  test::TestBatch data;
  for (int i = 0; i < 3; ++i) data.Add(test::SmallScene(3 + i, 30, 60 + i));
  data.Collate();
  Tape<float> tape;
  NetOutputs<float> out = net.Forward(params, data.batch, data.pairs, &tape);
  Var<float> loss = Add(Sum(Mul(out.reg, out.reg)), Sum(out.cls));
  BlockMask mask = BlockMask::All();
  if (!main_loss) {
    for (const Var<float>& p : out.pretext) {
      if (p.valid()) loss = Add(loss, Sum(p));
    }
    mask = SsliNet::PretextGradientMask();
  }
  // The first leaf of each parameter: the earliest point its gradient is final.
  const int num_parameters = static_cast<int>(net.layout().parameters().size());
  std::vector<int64_t> final_at(num_parameters, tape.num_steps());
  for (const ParameterLeaf<float>& leaf : tape.parameter_leaves()) {
    const int64_t offset = leaf.gradient - params.gradients();
    for (int p = 0; p < num_parameters; ++p) {
      if (net.layout().parameters()[p].offset == offset) {
        final_at[p] = std::min(final_at[p], leaf.steps_before);
      }
    }
  }
  std::vector<std::vector<float>> copies(num_parameters);
  int final_early = 0;
  tape.ObservedBackward(loss, mask, [&](int64_t first_done) {
    for (int p = 0; p < num_parameters; ++p) {
      if (!copies[p].empty() || first_done > final_at[p]) continue;
      const ParameterInfo& info = net.layout().parameters()[p];
      copies[p].assign(params.gradients() + info.offset,
                       params.gradients() + info.offset + info.size());
      if (first_done > 0) ++final_early;
    }
  });
  for (int p = 0; p < num_parameters; ++p) {
    const ParameterInfo& info = net.layout().parameters()[p];
    EXPECT_EQ(static_cast<int64_t>(copies[p].size()), info.size()) << info.name << " never final";
    EXPECT_EQ(std::memcmp(copies[p].data(), params.gradients() + info.offset,
                          sizeof(float) * info.size()),
              0)
        << info.name << " changed after it was reported final";
  }
  return final_early;
}

TEST(GradientFinalTest, NoGradientChangesAfterItIsReportedFinal) {
  NetConfig config = test::SmallConfig();
  // Most parameters become final before the sweep ends (what makes overlap pay).
  const int parameters = static_cast<int>(SsliNet(config).layout().parameters().size());
  EXPECT_GT(CheckFinalGradients(config, /*main_loss=*/true), parameters / 2);
  CheckFinalGradients(config, /*main_loss=*/false);
  config.task_weighting = TaskWeighting::kUncertainty;
  CheckFinalGradients(config, true);
  config.use_a2a = false;
  CheckFinalGradients(config, true);
}

TEST(GradientFinalTest, ObservedBackwardMatchesBackward) {
  SsliNet net(test::SmallConfig());
  test::TestBatch data;
  for (int i = 0; i < 2; ++i) data.Add(test::SmallScene(3, 30, 70 + i));
  data.Collate();
  std::vector<float> gradients[2];
  int64_t calls = 0, last = -1;
  for (int observed = 0; observed < 2; ++observed) {
    Parameters<float> params(net.layout());
    params.Initialize(6);
    Tape<float> tape;
    NetOutputs<float> out = net.Forward(params, data.batch, data.pairs, &tape);
    const Var<float> loss = Add(Sum(Mul(out.reg, out.reg)), Sum(out.cls));
    if (observed == 1) {
      tape.ObservedBackward(loss, BlockMask::All(), [&](int64_t first_done) {
        ++calls;
        EXPECT_TRUE(last < 0 || first_done <= last) << "progress goes down to 0";
        last = first_done;
      });
    } else {
      tape.Backward(loss);
    }
    gradients[observed].assign(params.gradients(), params.gradients() + params.size());
  }
  EXPECT_EQ(gradients[0], gradients[1]);
  EXPECT_GT(calls, 2);
  EXPECT_EQ(last, 0);
}

}  // namespace
}  // namespace ssli::nets
