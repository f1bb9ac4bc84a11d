// Fused NormalizedSum / LinearRelu: equal to the unfused composition, and
// finite-difference gradients for every term kind.
#include "nets/ops_fused.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "nets/ops_basic.h"
#include "nets/ops_linear.h"
#include "nets/ops_sequence.h"
#include "tests/nets/gradient_check.h"

namespace ssli::nets {
namespace {

using test::CheckTapeGradients;
using test::RandomMatrix;
using In = std::span<const Var<double>>;

GroupNormOptions Relu(int rows_per_sample = 1) {
  GroupNormOptions o;
  o.relu = true;
  o.rows_per_sample = rows_per_sample;
  return o;
}

TEST(OpsFusedTest, EqualsTheUnfusedComposition) {
  Tape<double> tape;
  const auto a = RandomMatrix(5, 3, 1), w = RandomMatrix(4, 7, 2), src = RandomMatrix(3, 4, 3),
             g = RandomMatrix(1, 4, 4), b = RandomMatrix(1, 4, 5), res = RandomMatrix(5, 4, 6);
  const std::vector<int32_t> rows = {2, 0, 2, 1, 1};
  Var<double> va = tape.Constant(5, 3, a.values.data()), vw = tape.Constant(4, 7, w.values.data()),
              vs = tape.Constant(3, 4, src.values.data()),
              vg = tape.Constant(1, 4, g.values.data()), vb = tape.Constant(1, 4, b.values.data()),
              vr = tape.Constant(5, 4, res.values.data());
  RowIndex idx = MakeRowIndex(&tape, rows, 3);
  SumTerms<double> terms;
  terms.Linear(va, vw, 2).Gather(vs, idx);
  Var<double> fused = NormalizedSum(terms, vg, vb, Relu(), vr);
  Var<double> plain =
      GroupNorm(Add(Linear(va, vw, Var<double>(), 2), GatherRows(vs, idx)), vg, vb, Relu(), vr);
  for (int64_t i = 0; i < fused.size(); ++i) EXPECT_NEAR(fused.value()[i], plain.value()[i], 1e-14);
  // A Conv term equals Im2Col1d + Linear.
  const auto x = RandomMatrix(2 * 6, 3, 7), wc = RandomMatrix(4, 9, 8);
  Var<double> vx = tape.Constant(12, 3, x.values.data()),
              vwc = tape.Constant(4, 9, wc.values.data());
  SumTerms<double> conv;
  conv.Conv(vx, vwc, 6, 3, 2);
  Var<double> fc = NormalizedSum(conv, vg, vb, Relu(3));
  Var<double> pc = GroupNorm(Linear(Im2Col1d(vx, 6, 3, 2, 1), vwc), vg, vb, Relu(3));
  ASSERT_EQ(fc.rows(), 6);
  for (int64_t i = 0; i < fc.size(); ++i) EXPECT_NEAR(fc.value()[i], pc.value()[i], 1e-14);
  const double bias[4] = {0.1, -0.2, 0.3, -5};
  Var<double> lr = LinearRelu(va, tape.Constant(4, 3, w.values.data()), tape.Constant(1, 4, bias));
  Var<double> pl =
      Relu(Linear(va, tape.Constant(4, 3, w.values.data()), tape.Constant(1, 4, bias)));
  for (int64_t i = 0; i < lr.size(); ++i) EXPECT_NEAR(lr.value()[i], pl.value()[i], 1e-15);
}

TEST(OpsFusedTest, LinearGatherResidualGradients) {
  const auto a = RandomMatrix(5, 3, 11), a2 = RandomMatrix(5, 2, 12), w = RandomMatrix(4, 7, 13),
             src = RandomMatrix(3, 4, 14), g = RandomMatrix(1, 4, 15, 0.5, 1.5),
             b = RandomMatrix(1, 4, 16), res = RandomMatrix(5, 4, 17);
  const std::vector<int32_t> rows = {2, 0, 2, 1, 1};
  EXPECT_TRUE(CheckTapeGradients(
      [&](Tape<double>* t, In in) {
        SumTerms<double> terms;
        // Two windows of one weight, plus a gather with repeated rows.
        terms.Linear(in[0], in[2], 0)
            .Linear(in[1], in[2], 5)
            .Gather(in[3], MakeRowIndex(t, rows, 3));
        return NormalizedSum(terms, in[4], in[5], Relu(), in[6]);
      },
      {a, a2, w, src, g, b, res}));
  GroupNormOptions grouped;
  grouped.groups = 2;
  EXPECT_TRUE(CheckTapeGradients(
      [&](Tape<double>*, In in) {
        SumTerms<double> terms;
        terms.Linear(in[0], in[1]);
        return NormalizedSum(terms, in[2], in[3], grouped);
      },
      {a, RandomMatrix(4, 3, 18), g, b}));
  EXPECT_TRUE(
      CheckTapeGradients([](Tape<double>*, In in) { return LinearRelu(in[0], in[1], in[2]); },
                         {a, RandomMatrix(4, 3, 19), b}));
}

TEST(OpsFusedTest, ConvTermGradients) {
  const auto x = RandomMatrix(2 * 6, 3, 21), g = RandomMatrix(1, 4, 22, 0.5, 1.5),
             b = RandomMatrix(1, 4, 23), res3 = RandomMatrix(12, 4, 24);
  struct Case {
    int kernel, stride;
  };
  for (const Case c : {Case{3, 1}, Case{3, 2}, Case{1, 2}, Case{1, 1}}) {
    const int out_steps = ConvOutputSteps(6, c.kernel, c.stride, (c.kernel - 1) / 2);
    const auto w = RandomMatrix(4, 3 * c.kernel, 25 + c.kernel);
    EXPECT_TRUE(CheckTapeGradients(
        [&](Tape<double>*, In in) {
          SumTerms<double> terms;
          terms.Conv(in[0], in[1], 6, c.kernel, c.stride);
          Var<double> residual = out_steps == 6 ? in[4] : Var<double>();
          return NormalizedSum(terms, in[2], in[3], Relu(out_steps), residual);
        },
        {x, w, g, b, res3}))
        << "kernel " << c.kernel << " stride " << c.stride;
  }
}

TEST(OpsFusedTest, GraphTermGradients) {
  std::mt19937_64 rng(31);
  io::EdgeList r1, r2;
  for (int e = 0; e < 9; ++e) {
    r1.u.push_back(rng() % 6);
    r1.v.push_back(rng() % 6);
  }
  r2.u = {0, 5};
  r2.v = {3, 3};
  const auto x = RandomMatrix(6, 3, 32), w = RandomMatrix(4, 9, 33),
             g = RandomMatrix(1, 4, 34, 0.5, 1.5), b = RandomMatrix(1, 4, 35);
  EXPECT_TRUE(CheckTapeGradients(
      [&](Tape<double>* t, In in) {
        const io::EdgeList* rel[2] = {&r1, &r2};
        SumTerms<double> terms;
        terms.Graph(in[0], in[1], MakeGraphRelations(t, 6, rel));
        return NormalizedSum(terms, in[2], in[3], Relu());
      },
      {x, w, g, b}));
}

}  // namespace
}  // namespace ssli::nets

namespace ssli::nets {
namespace {

TEST(OpsFusedTest, EmptyInputs) {
  // No sequences, no pairs: every term kind yields an empty normalised sum.
  Tape<double> tape;
  const double g[4] = {1, 1, 1, 1}, b[4] = {0, 0, 0, 0};
  Var<double> gamma = tape.Constant(1, 4, g), beta = tape.Constant(1, 4, b);
  SumTerms<double> conv;
  conv.Conv(tape.Zeros(0, 3), tape.Zeros(4, 9), 20, 3, 2);
  EXPECT_EQ(NormalizedSum(conv, gamma, beta, Relu(10)).rows(), 0);
  SumTerms<double> gather;
  gather.Gather(tape.Zeros(5, 4), MakeRowIndex(&tape, {}, 5));
  EXPECT_EQ(NormalizedSum(gather, gamma, beta, Relu()).rows(), 0);
}

TEST(OpsFusedTest, FusedReluPropagatesNan) {
  // float, the training type: a NaN residual entry and a NaN input row come
  // out as NaN (not as 0), every other entry stays finite.
  Tape<float> tape;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> a = {1, -2, 3, 0.5f, -1, 2};                  // 2 x 3
  std::vector<float> w = {1, 0, 0, 0, 1, 0, 0, 0, 1, -1, -1, -1};  // 4 x 3
  std::vector<float> res(8, -10.0f);  // pushes every normalised value below 0
  res[5] = nan;
  const float g[4] = {1, 1, 1, 1}, b[4] = {0, 0, 0, 0};
  SumTerms<float> terms;
  terms.Linear(tape.Constant(2, 3, a.data()), tape.Constant(4, 3, w.data()));
  const Var<float> y = NormalizedSum(terms, tape.Constant(1, 4, g), tape.Constant(1, 4, b), Relu(),
                                     tape.Constant(2, 4, res.data()));
  for (int i = 0; i < 8; ++i) {
    if (i == 5) {
      EXPECT_TRUE(std::isnan(y.value()[i])) << y.value()[i];
    } else {
      EXPECT_EQ(y.value()[i], 0.0f) << i;
    }
  }
  a[4] = nan;  // row 1
  const float bias[4] = {0, 0, 0, 0};
  const Var<float> lr = LinearRelu(tape.Constant(2, 3, a.data()), tape.Constant(4, 3, w.data()),
                                   tape.Constant(1, 4, bias));
  // Row 0: relu(a0 W^T) = relu(1, -2, 3, -2) by hand; row 1: all NaN.
  const float row0[4] = {1, 0, 3, 0};
  for (int o = 0; o < 4; ++o) {
    EXPECT_EQ(lr.value()[o], row0[o]) << o;
    EXPECT_TRUE(std::isnan(lr.value()[4 + o])) << o;
  }
}

}  // namespace
}  // namespace ssli::nets
