// The full SSL-Interactions network: parameter counts (SPEC §5 cross-check),
// shapes, batch independence, float/double agreement and a whole-model
// finite-difference gradient check.
#include "nets/ssli_net.h"

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "nets/ops_basic.h"
#include "tests/nets/gradient_check.h"
#include "tests/nets/model_fixture.h"

namespace ssli::nets {
namespace {

int64_t BlockSize(const SsliNet& net, NetBlock block) {
  return net.layout().blocks().at(block).size;
}

TEST(SsliNetTest, ParameterCountsMatchLaneGcnLayerDefinitions) {
  // SPEC §5 without pretext heads; counts worked out from LaneGCN's layers.py / lanegcn.py:
  //   ActorNet: Res1d groups 237,120 + laterals 86,784 + output Res1d 98,816
  //   MapNet: input/seg MLPs 2 x 17,024 + 2 LaneConv blocks x 262,656
  //   M2A: 2 Att(128, 128) x 132,736;  A2A: 4 x 132,736
  //   Header: 6 x (LinearRes 33,280 + Linear 7,740) + AttDest 50,048 + cls 33,409
  SsliNet net(NetConfig{});
  EXPECT_EQ(BlockSize(net, kActorNetBlock), 422720);
  EXPECT_EQ(BlockSize(net, kMapNetBlock), 559360);
  EXPECT_EQ(BlockSize(net, kM2ABlock), 265472);
  EXPECT_EQ(BlockSize(net, kA2ABlock), 530944);
  EXPECT_EQ(BlockSize(net, kHeaderBlock), 329577);
  EXPECT_EQ(net.layout().size(), 2108073);
  for (int b = kFirstPretextBlock; b < kNumNetBlocks; ++b) {
    EXPECT_EQ(BlockSize(net, static_cast<NetBlock>(b)), 0);
  }
}

TEST(SsliNetTest, FixedWeightLayoutIsUnchangedByTheTaskWeightsOption) {
  // The paper's nets (fixed lambdas) have exactly the nine blocks and the
  // parameter count they had before learned task weights existed; the
  // learned variant adds one parameter per head in a tenth block.
  SsliNet plain(NetConfig{});
  EXPECT_EQ(plain.config().task_weighting, TaskWeighting::kFixed);
  EXPECT_EQ(plain.layout().blocks().size(), 9u);
  EXPECT_EQ(plain.layout().size(), 2108073);
  EXPECT_EQ(plain.layout().FindBlock("task_weights"), -1);
  EXPECT_EQ(plain.layout().blocks().back().name, "pretext_ti");
  NetConfig heads;
  heads.pretext = {true, true, true, true};
  const int64_t with_heads = 2108073 + 4 * (50176 + 33280) + 129 * (6 + 24 + 18 + 30);
  EXPECT_EQ(SsliNet(heads).layout().size(), with_heads);
  EXPECT_EQ(SsliNet(heads).layout().blocks().size(), 9u);
  heads.task_weighting = TaskWeighting::kUncertainty;
  SsliNet learned(heads);
  EXPECT_EQ(learned.layout().size(), with_heads + 4);
  EXPECT_EQ(BlockSize(learned, kTaskWeightsBlock), 4);
}

TEST(SsliNetTest, FullLaneGcnDiffersExactlyByA2mAndM2m) {
  // LaneGCN proper: 4 MapNet blocks, A2A x 2, plus A2M and M2M = 3,701,161. A2M is
  // Linear(132, 128, GN) 17,152 + 2 Att 265,472; M2M is 4 LaneConv blocks 1,050,624.
  NetConfig c;
  c.map_blocks = 4;
  c.a2a_blocks = 2;
  SsliNet net(c);
  EXPECT_EQ(net.layout().size() + 17152 + 265472 + 1050624, 3701161);
}

TEST(SsliNetTest, PretextHeadAndVariantCounts) {
  NetConfig c;
  c.pretext = {true, true, true, true};
  SsliNet net(c);
  // LinearRes(129, 128) 50,176 + LinearRes(128, 128) 33,280 + Linear(128, 6 x outputs).
  EXPECT_EQ(BlockSize(net, PretextHeadBlock(interact::PretextTask::kRangeGap)),
            50176 + 33280 + 128 * 6 + 6);
  EXPECT_EQ(BlockSize(net, PretextHeadBlock(interact::PretextTask::kClosestDistance)),
            50176 + 33280 + 128 * 24 + 24);
  EXPECT_EQ(BlockSize(net, PretextHeadBlock(interact::PretextTask::kDirectionOfMovement)),
            50176 + 33280 + 128 * 18 + 18);
  EXPECT_EQ(BlockSize(net, PretextHeadBlock(interact::PretextTask::kTypeOfInteraction)),
            50176 + 33280 + 128 * 30 + 30);
  NetConfig no_a2a;
  no_a2a.use_a2a = false;
  EXPECT_EQ(SsliNet(no_a2a).layout().size(), 2108073 - 530944);
}

TEST(SsliNetTest, OutputShapesAndRegressionAroundActorCentres) {
  test::TestBatch tb;
  tb.Add(test::SmallScene(3, 30, 1));
  tb.Add(test::SmallScene(4, 30, 2));
  tb.Collate();
  SsliNet net(test::SmallConfig());
  Parameters<float> params(net.layout());
  params.Initialize(1);
  Tape<float> tape;
  NetOutputs<float> out = net.Forward(params, tb.batch, tb.pairs, &tape);
  const int n = tb.batch.num_actors();
  EXPECT_EQ(out.actor_features.rows(), n);
  EXPECT_EQ(out.actor_features.cols(), 8);
  EXPECT_EQ(out.reg.rows(), n);
  EXPECT_EQ(out.reg.cols(), 6 * 30 * 2);
  EXPECT_EQ(out.cls.rows(), n);
  EXPECT_EQ(out.cls.cols(), 6);
  for (int t = 0; t < interact::kNumPretextTasks; ++t) {
    EXPECT_EQ(out.pretext[t].rows(), static_cast<int>(tb.pairs.size()));
    const int outputs[] = {1, 4, 3, 5};  // rg, cd, dm, ti
    EXPECT_EQ(out.pretext[t].cols(), 6 * outputs[t]);
  }
  // An untrained net predicts offsets of order 1 around each actor's centre.
  for (int a = 0; a < n; ++a) {
    for (int c = 0; c < 2; ++c) {
      EXPECT_NEAR(out.reg.value(a, c), tb.batch.ctrs(a, c), 5.0);
    }
  }
}

std::vector<double> RowsOf(const Var<double>& v, int first, int count) {
  return std::vector<double>(v.value() + static_cast<int64_t>(first) * v.cols(),
                             v.value() + static_cast<int64_t>(first + count) * v.cols());
}

TEST(SsliNetTest, SceneOutputsDoNotDependOnBatchMates) {
  // A lane-less one-actor scene before scene B must not shift B's pairs (LaneGCN's bug).
  io::SceneTensors lonely = test::SmallScene(1, 1, 3);
  lonely.graph = io::LaneGraph();
  const io::SceneTensors b = test::SmallScene(4, 30, 4);
  SsliNet net(test::SmallConfig());
  Parameters<double> params(net.layout());
  test::RandomizeParameters(5, &params);

  test::TestBatch alone, mixed;
  alone.Add(b);
  alone.Collate();
  mixed.Add(lonely);
  mixed.Add(b);
  mixed.Collate();
  Tape<double> t1, t2;
  NetOutputs<double> o1 = net.Forward(params, alone.batch, alone.pairs, &t1);
  NetOutputs<double> o2 = net.Forward(params, mixed.batch, mixed.pairs, &t2);
  ASSERT_EQ(mixed.batch.actor_offset[1], 1);
  const auto reg1 = RowsOf(o1.reg, 0, 4), reg2 = RowsOf(o2.reg, 1, 4);
  const auto cls1 = RowsOf(o1.cls, 0, 4), cls2 = RowsOf(o2.cls, 1, 4);
  for (size_t i = 0; i < reg1.size(); ++i) ASSERT_NEAR(reg1[i], reg2[i], 1e-10) << i;
  for (size_t i = 0; i < cls1.size(); ++i) ASSERT_NEAR(cls1[i], cls2[i], 1e-10) << i;
  // Pretext pairs of B come after the (pair-less) lonely scene's.
  const auto rg1 = RowsOf(o1.pretext[0], 0, 3), rg2 = RowsOf(o2.pretext[0], 0, 3);
  for (size_t i = 0; i < rg1.size(); ++i) ASSERT_NEAR(rg1[i], rg2[i], 1e-10) << i;
}

TEST(SsliNetTest, FloatForwardMatchesDouble) {
  test::TestBatch tb;
  tb.Add(test::SmallScene(3, 30, 6));
  tb.Add(test::SmallScene(2, 30, 7));
  tb.Collate();
  SsliNet net(test::SmallConfig());
  Parameters<double> pd(net.layout());
  test::RandomizeParameters(8, &pd);
  Parameters<float> pf(net.layout());
  pf.CopyValuesFrom(pd);
  Tape<double> td;
  Tape<float> tf;
  NetOutputs<double> od = net.Forward(pd, tb.batch, tb.pairs, &td);
  NetOutputs<float> of = net.Forward(pf, tb.batch, tb.pairs, &tf);
  for (int64_t i = 0; i < od.reg.size(); ++i) {
    ASSERT_NEAR(of.reg.value()[i], od.reg.value()[i], 1e-3 * (1 + std::abs(od.reg.value()[i])));
  }
  for (int64_t i = 0; i < od.cls.size(); ++i)
    ASSERT_NEAR(of.cls.value()[i], od.cls.value()[i], 1e-3);
}

// sum(R .* [reg - centres, cls, pretext...]) for fixed random R of scale
// 1/sqrt(size) (so the loss is O(1) and its rounding error tiny).
Var<double> WeightedOutputs(const NetOutputs<double>& out, const io::SceneBatch& batch,
                            Tape<double>* tape, bool main, bool pretext, bool cls = false) {
  std::vector<Var<double>> terms;
  auto weigh = [&](const Var<double>& v, uint64_t seed) {
    const double scale = 1.0 / std::sqrt(static_cast<double>(std::max<int64_t>(v.size(), 1)));
    const test::TestMatrix r = test::RandomMatrix(v.rows(), v.cols(), seed, -scale, scale);
    terms.push_back(Sum(Mul(v, tape->Constant(v.rows(), v.cols(), r.values.data()))));
  };
  if (main) {
    Var<double> centres = tape->Constant(out.reg.rows(), out.reg.cols());
    for (int a = 0; a < out.reg.rows(); ++a) {
      for (int j = 0; j < out.reg.cols(); ++j) {
        centres.mutable_value()[static_cast<int64_t>(a) * out.reg.cols() + j] =
            batch.ctrs(a, j % 2);
      }
    }
    weigh(Sub(out.reg, centres), 11);
  }
  if (cls) weigh(out.cls, 12);
  if (pretext) {
    for (int t = 0; t < interact::kNumPretextTasks; ++t) weigh(out.pretext[t], 13 + t);
  }
  Var<double> total = terms[0];
  for (size_t i = 1; i < terms.size(); ++i) total = Add(total, terms[i]);
  return total;
}

// MapNet on the rows M2A reads (the default) against every row: the same
// outputs and parameter gradients, on scenes where M2A reads part of the
// map, a lane-less scene, and a batch whose actors are all far from lanes.
TEST(SsliNetTest, MapNetOnReadRowsMatchesAllRows) {
  SyntheticSceneOptions spread;
  spread.actors = 3;
  spread.lane_nodes = 80;
  spread.box = 60.0;
  spread.nodes_per_lane = 4;
  io::SceneTensors lonely = test::SmallScene(1, 1, 33);
  lonely.graph = io::LaneGraph();
  io::SceneTensors far = test::SmallScene(2, 30, 34);
  for (int i = 0; i < far.graph.num_nodes(); ++i) far.graph.ctrs(i, 0) += 500.0f;
  test::TestBatch mixed, distant;
  mixed.Add(MakeSyntheticScene(spread, 31));
  mixed.Add(lonely);
  mixed.Add(MakeSyntheticScene(spread, 32));
  mixed.Collate();
  distant.Add(far);
  distant.Collate();
  SsliNet net(test::SmallConfig());
  Parameters<double> params(net.layout());
  test::RandomizeParameters(35, &params);
  for (const test::TestBatch* tb : {&mixed, &distant}) {
    {  // M2A reads part of the map only (none of the distant one).
      Tape<double> tape;
      const AttentionPairs<double> pairs = BuildAttentionPairs(
          &tape, tb->batch.ctrs, std::span<const int>(tb->batch.actor_offset), tb->batch.graph.ctrs,
          std::span<const int>(tb->batch.node_offset), 12.0);
      EXPECT_LT(pairs.used_context.size, tb->batch.graph.num_nodes() * 3 / 4);
      if (tb == &distant) {
        EXPECT_EQ(pairs.size, 0);
      }
    }
    std::vector<double> values[2], gradients[2];
    for (const MapNetRows rows : {MapNetRows::kAll, MapNetRows::kReadByM2A}) {
      net.set_map_net_rows(rows);
      Tape<double> tape;
      params.ZeroGradients();
      const NetOutputs<double> out = net.Forward(params, tb->batch, tb->pairs, &tape);
      tape.Backward(WeightedOutputs(out, tb->batch, &tape, true, true, true));
      const int k = rows == MapNetRows::kAll ? 0 : 1;
      for (const Var<double>& v : {out.reg, out.cls, out.pretext[0], out.pretext[3]}) {
        values[k].insert(values[k].end(), v.value(), v.value() + v.size());
      }
      gradients[k].assign(params.gradients(), params.gradients() + params.size());
    }
    net.set_map_net_rows(MapNetRows::kReadByM2A);
    ASSERT_EQ(values[0].size(), values[1].size());
    for (size_t i = 0; i < values[0].size(); ++i)
      ASSERT_NEAR(values[0][i], values[1][i], 1e-11) << i;
    double map_gradient = 0;
    const ParameterBlock& map_block = net.layout().blocks().at(kMapNetBlock);
    for (size_t i = 0; i < gradients[0].size(); ++i) {
      ASSERT_NEAR(gradients[0][i], gradients[1][i], 1e-11) << i;
      if (static_cast<int64_t>(i) >= map_block.offset &&
          static_cast<int64_t>(i) < map_block.offset + map_block.size) {
        map_gradient += std::abs(gradients[1][i]);
      }
    }
    // The map reaches the loss only through M2A pairs.
    if (tb == &distant) {
      EXPECT_EQ(map_gradient, 0.0);
    } else {
      EXPECT_GT(map_gradient, 0.0);
    }
  }
}

TEST(SsliNetTest, WholeModelGradientMatchesFiniteDifferences) {
  test::TestBatch tb;
  tb.Add(test::SmallScene(3, 30, 21));
  tb.Add(test::SmallScene(3, 30, 22));
  tb.Collate();
  SsliNet net(test::SmallConfig());
  Parameters<double> params(net.layout());
  test::RandomizeParameters(23, &params);
  auto loss = [&](bool gradient) {
    Tape<double> tape;
    tape.set_recording(gradient);
    NetOutputs<double> out = net.Forward(params, tb.batch, tb.pairs, &tape);
    Var<double> l = WeightedOutputs(out, tb.batch, &tape, true, true);
    if (gradient) tape.Backward(l);
    return l.value()[0];
  };
  params.ZeroGradients();
  loss(true);
  // 12 parameters per block, spread over each block from its first to its last.
  // A ReLU kink lies within ~1e-4 of this point for some parameters, so the
  // stencil reaches only +-1e-5; the O(1) loss keeps the rounding error of
  // the differences near 1e-10.
  const double h = 5e-6;
  int checked = 0;
  double worst = 0;
  for (const ParameterBlock& block : net.layout().blocks()) {
    if (block.size == 0) continue;
    for (int k = 0; k < 12; ++k) {
      const int64_t i = block.offset + (block.size - 1) * k / 11;
      double* v = params.values() + i;
      const double x0 = *v;
      double l[4];
      const double offsets[4] = {2 * h, h, -h, -2 * h};
      for (int j = 0; j < 4; ++j) {
        *v = x0 + offsets[j];
        l[j] = loss(false);
      }
      *v = x0;
      const double fd = (-l[0] + 8 * l[1] - 8 * l[2] + l[3]) / (12 * h);
      const double g = params.gradients()[i];
      const double err = std::abs(fd - g) / std::max({std::abs(fd), std::abs(g), 1e-3});
      if (err > worst) {
        worst = err;
        RecordProperty("worst_parameter", block.name + " " + std::to_string(i - block.offset));
      }
      EXPECT_LT(err, 1e-6) << block.name << " parameter " << i - block.offset << ": fd " << fd
                           << ", tape " << g;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 12 * 9);
  std::ostringstream worst_text;
  worst_text << worst;
  RecordProperty("max_relative_error", worst_text.str());
}

}  // namespace
}  // namespace ssli::nets
