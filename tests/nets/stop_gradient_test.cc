// SPEC §6 stop-gradient: a pretext loss restricted to {a2a, pretext_*}
// leaves exactly zero gradient in every other block, one forward pass serves
// both losses, and the no-A2A variants keep bit-identical backbones -- also
// with learned task weights, whose block only the pretext terms reach.
#include <cmath>
#include <functional>
#include <span>
#include <vector>

#include <gtest/gtest.h>

#include "nets/ops_basic.h"
#include "nets/ssli_net.h"
#include "tests/nets/gradient_check.h"
#include "tests/nets/model_fixture.h"

namespace ssli::nets {
namespace {

template <typename T>
Var<T> Weighted(const Var<T>& v, uint64_t seed) {
  const double scale = 1.0 / std::sqrt(static_cast<double>(std::max<int64_t>(v.size(), 1)));
  const test::TestMatrix r = test::RandomMatrix(v.rows(), v.cols(), seed, -scale, scale);
  return Sum(Mul(v, v.tape()->Constant(v.rows(), v.cols(), r.values.data())));
}

template <typename T>
Var<T> MainLoss(const NetOutputs<T>& out) {
  return Add(Weighted(out.reg, 1), Weighted(out.cls, 2));
}

template <typename T>
Var<T> PretextLoss(const NetOutputs<T>& out) {
  Var<T> total = Weighted(out.pretext[0], 3);
  for (int t = 1; t < interact::kNumPretextTasks; ++t)
    total = Add(total, Weighted(out.pretext[t], 3 + t));
  return total;
}

bool IsPretextBlock(int b) { return SsliNet::PretextGradientMask().Allows(b); }

class StopGradientTest : public ::testing::Test {
 protected:
  StopGradientTest() : net_(test::SmallConfig()) {
    tb_.Add(test::SmallScene(3, 30, 71));
    tb_.Add(test::SmallScene(4, 30, 72));
    tb_.Collate();
  }
  test::TestBatch tb_;
  SsliNet net_;
};

TEST_F(StopGradientTest, PretextLossReachesOnlyA2aAndHeads) {
  Parameters<double> params(net_.layout());
  test::RandomizeParameters(73, &params);
  Tape<double> tape;
  NetOutputs<double> out = net_.Forward(params, tb_.batch, tb_.pairs, &tape);
  tape.Backward(PretextLoss(out), SsliNet::PretextGradientMask());
  for (int b = 0; b < kNumNetBlocks; ++b) {
    std::span<const double> g = params.block_gradients(b);
    if (IsPretextBlock(b)) {
      EXPECT_GT(params.BlockGradientNorm(b), 0) << NetBlockName(static_cast<NetBlock>(b));
    } else {
      for (size_t i = 0; i < g.size(); ++i) {
        ASSERT_EQ(g[i], 0.0) << NetBlockName(static_cast<NetBlock>(b)) << " [" << i << "]";
      }
    }
  }
  // The restricted gradient is the true partial derivative for the allowed
  // blocks: the pretext loss depends on A2A parameters only through A2A.
  const std::vector<double> restricted(params.gradients(), params.gradients() + params.size());
  auto pretext_loss = [&]() {
    Tape<double> t;
    t.set_recording(false);
    return PretextLoss(net_.Forward(params, tb_.batch, tb_.pairs, &t)).value()[0];
  };
  const double h = 1e-5;
  for (int b : {static_cast<int>(kA2ABlock),
                static_cast<int>(PretextHeadBlock(interact::PretextTask::kTypeOfInteraction))}) {
    const ParameterBlock& block = net_.layout().blocks()[b];
    for (int k = 0; k < 10; ++k) {
      const int64_t i = block.offset + (block.size - 1) * k / 9;
      double* v = params.values() + i;
      const double x0 = *v;
      double l[4];
      const double offsets[4] = {2 * h, h, -h, -2 * h};
      for (int j = 0; j < 4; ++j) {
        *v = x0 + offsets[j];
        l[j] = pretext_loss();
      }
      *v = x0;
      const double fd = (-l[0] + 8 * l[1] - 8 * l[2] + l[3]) / (12 * h);
      EXPECT_LT(
          std::abs(fd - restricted[i]) / std::max({std::abs(fd), std::abs(restricted[i]), 1e-3}),
          1e-6)
          << block.name << " [" << i - block.offset << "] fd " << fd << " tape " << restricted[i];
    }
  }
}

TEST_F(StopGradientTest, OneForwardServesBothLosses) {
  Parameters<float> params(net_.layout());
  params.Initialize(74);
  // Main loss alone.
  Tape<float> tape;
  NetOutputs<float> out = net_.Forward(params, tb_.batch, tb_.pairs, &tape);
  tape.Backward(MainLoss(out));
  const std::vector<float> main_only(params.gradients(), params.gradients() + params.size());
  // Pretext alone (restricted), on the same forward pass.
  params.ZeroGradients();
  tape.Backward(PretextLoss(out), SsliNet::PretextGradientMask());
  const std::vector<float> pretext_only(params.gradients(), params.gradients() + params.size());
  // Both, in one accumulator: main sweep, then the restricted pretext sweep.
  params.ZeroGradients();
  tape.Backward(MainLoss(out));
  tape.Backward(PretextLoss(out), SsliNet::PretextGradientMask());
  for (int b = 0; b < kNumNetBlocks; ++b) {
    const ParameterBlock& block = net_.layout().blocks()[b];
    for (int64_t i = block.offset; i < block.offset + block.size; ++i) {
      if (IsPretextBlock(b)) {
        ASSERT_EQ(params.gradients()[i], main_only[i] + pretext_only[i]) << block.name;
      } else {
        ASSERT_EQ(params.gradients()[i], main_only[i]) << block.name;  // bit-identical
      }
    }
  }
  EXPECT_GT(params.BlockGradientNorm(kA2ABlock), 0);
}

// The paper's control (SPEC §6): `steps` SGD steps (lr 0.01) of the no-A2A
// net without pretext heads (main loss) and of `with_pretext` (main loss,
// then `pretext_backward`), side by side from the same initialisation on
// the same two scenes.
struct SideBySide {
  SsliNet plain, with_pretext;
  Parameters<float> pa, pb;
  SideBySide(const NetConfig& plain_config, const NetConfig& pretext_config, uint64_t seed)
      : plain(plain_config),
        with_pretext(pretext_config),
        pa(plain.layout()),
        pb(with_pretext.layout()) {
    pa.Initialize(seed);
    pb.Initialize(seed);
  }
};

using PretextBackward =
    std::function<void(const SsliNet&, const NetOutputs<float>&, Parameters<float>*, Tape<float>*)>;

void TrainSideBySide(SideBySide* run, uint64_t scene_seed, int steps,
                     const PretextBackward& pretext_backward) {
  test::TestBatch tb;
  tb.Add(test::SmallScene(3, 30, scene_seed));
  tb.Add(test::SmallScene(3, 30, scene_seed + 1));
  tb.Collate();
  Tape<float> ta, tb_tape;
  for (int step = 0; step < steps; ++step) {
    run->pa.ZeroGradients();
    run->pb.ZeroGradients();
    ta.Reset();
    tb_tape.Reset();
    NetOutputs<float> oa = run->plain.Forward(run->pa, tb.batch, tb.pairs, &ta);
    ta.Backward(MainLoss(oa));
    NetOutputs<float> ob = run->with_pretext.Forward(run->pb, tb.batch, tb.pairs, &tb_tape);
    tb_tape.Backward(MainLoss(ob));
    pretext_backward(run->with_pretext, ob, &run->pb, &tb_tape);
    for (Parameters<float>* p : {&run->pa, &run->pb}) {
      for (int64_t i = 0; i < p->size(); ++i) p->values()[i] -= 0.01f * p->gradients()[i];
    }
  }
}

NetConfig NoA2aWithoutPretext() {
  NetConfig plain = test::SmallConfig();
  plain.use_a2a = false;
  plain.pretext = {false, false, false, false};
  return plain;
}

TEST(StopGradientVariantTest, NoA2aVariantsKeepBitIdenticalBackbones) {
  // Ten SGD steps of the no-A2A model with and without all pretext heads.
  NetConfig with_pretext = NoA2aWithoutPretext();
  with_pretext.pretext = {true, true, true, true};
  SideBySide run(NoA2aWithoutPretext(), with_pretext, 77);
  TrainSideBySide(
      &run, 75, 10,
      [](const SsliNet&, const NetOutputs<float>& out, Parameters<float>*, Tape<float>* tape) {
        tape->Backward(PretextLoss(out), SsliNet::PretextGradientMask());
      });
  // The backbone blocks come first in both layouts, at the same offsets.
  ASSERT_EQ(run.pa.size(), run.plain.layout().blocks()[kHeaderBlock].offset +
                               run.plain.layout().blocks()[kHeaderBlock].size);
  EXPECT_GT(run.pb.BlockGradientNorm(PretextHeadBlock(interact::PretextTask::kRangeGap)), 0);
  for (int64_t i = 0; i < run.pa.size(); ++i) {
    ASSERT_EQ(run.pa.values()[i], run.pb.values()[i]) << i;
  }
}

// The pretext terms as BackwardPretext() takes them, lambda = 1.
template <typename T>
std::vector<PretextTerm<T>> PretextTerms(const NetOutputs<T>& out) {
  std::vector<PretextTerm<T>> terms;
  for (int t = 0; t < interact::kNumPretextTasks; ++t) {
    PretextTerm<T> term;
    term.task = t;
    term.loss = Weighted(out.pretext[t], 3 + t);
    terms.push_back(term);
  }
  return terms;
}

NetConfig LearnedWeights(NetConfig config) {
  config.task_weighting = TaskWeighting::kUncertainty;
  return config;
}

TEST(StopGradientLearnedWeightsTest, PretextTermsReachOnlyA2aHeadsAndTaskWeights) {
  test::TestBatch tb;
  tb.Add(test::SmallScene(3, 30, 91));
  tb.Add(test::SmallScene(4, 30, 92));
  tb.Collate();
  SsliNet net(LearnedWeights(test::SmallConfig()));
  ASSERT_EQ(net.layout().blocks().size(), static_cast<size_t>(kTaskWeightsBlock) + 1);
  Parameters<double> params(net.layout());
  test::RandomizeParameters(93, &params);
  Tape<double> tape;
  NetOutputs<double> out = net.Forward(params, tb.batch, tb.pairs, &tape);
  const std::vector<PretextTerm<double>> terms = PretextTerms(out);
  net.BackwardPretext(&params, std::span<const PretextTerm<double>>(terms), &tape);
  for (int b = 0; b <= kTaskWeightsBlock; ++b) {
    const std::span<const double> g = params.block_gradients(b);
    if (IsPretextBlock(b)) {
      EXPECT_GT(params.BlockGradientNorm(b), 0) << NetBlockName(static_cast<NetBlock>(b));
    } else {
      for (size_t i = 0; i < g.size(); ++i) {
        ASSERT_EQ(g[i], 0.0) << NetBlockName(static_cast<NetBlock>(b)) << " [" << i << "]";
      }
    }
  }
  // The main loss never reaches the task weights.
  params.ZeroGradients();
  tape.Backward(MainLoss(out));
  for (double g : params.block_gradients(kTaskWeightsBlock)) EXPECT_EQ(g, 0.0);
}

TEST(StopGradientLearnedWeightsTest, BackboneGradientIsTheFixedWeightNets) {
  // Same seed, same shared parameters: the main loss's gradient, and the sum
  // with the pretext sweep outside A2A and the heads, are bit-identical with
  // and without the task_weights block.
  test::TestBatch tb;
  tb.Add(test::SmallScene(3, 30, 94));
  tb.Collate();
  SsliNet fixed(test::SmallConfig()), learned(LearnedWeights(test::SmallConfig()));
  Parameters<float> pf(fixed.layout()), pl(learned.layout());
  pf.Initialize(95);
  pl.Initialize(95);
  Tape<float> tf, tl;
  const NetOutputs<float> of = fixed.Forward(pf, tb.batch, tb.pairs, &tf);
  const NetOutputs<float> ol = learned.Forward(pl, tb.batch, tb.pairs, &tl);
  tf.Backward(MainLoss(of));
  tl.Backward(MainLoss(ol));
  const std::vector<PretextTerm<float>> terms_f = PretextTerms(of), terms_l = PretextTerms(ol);
  // s_t = 0: exp(-s_t) = 1, the fixed lambdas.
  fixed.BackwardPretext(&pf, std::span<const PretextTerm<float>>(terms_f), &tf);
  learned.BackwardPretext(&pl, std::span<const PretextTerm<float>>(terms_l), &tl);
  for (int64_t i = 0; i < pf.size(); ++i) ASSERT_EQ(pl.gradients()[i], pf.gradients()[i]) << i;
  EXPECT_EQ(ol.reg.value()[0], of.reg.value()[0]);
}

TEST(StopGradientLearnedWeightsTest, NoA2aVariantsKeepBitIdenticalBackbones) {
  // The paper's control with learned weights: ten SGD steps of no-A2A with
  // and without all pretext heads and their task weights.
  NetConfig with_pretext = LearnedWeights(NoA2aWithoutPretext());
  with_pretext.pretext = {true, true, true, true};
  SideBySide run(NoA2aWithoutPretext(), with_pretext, 98);
  TrainSideBySide(&run, 96, 10,
                  [](const SsliNet& net, const NetOutputs<float>& out, Parameters<float>* params,
                     Tape<float>* tape) {
                    const std::vector<PretextTerm<float>> terms = PretextTerms(out);
                    net.BackwardPretext(params, std::span<const PretextTerm<float>>(terms), tape);
                  });
  EXPECT_GT(run.pb.BlockGradientNorm(kTaskWeightsBlock), 0);
  // The learned weights moved away from 1 (s_t away from 0).
  for (float s : run.pb.block_values(kTaskWeightsBlock)) EXPECT_NE(s, 0.0f);
  for (int64_t i = 0; i < run.pa.size(); ++i) {
    ASSERT_EQ(run.pa.values()[i], run.pb.values()[i]) << i;
  }
}

}  // namespace
}  // namespace ssli::nets
