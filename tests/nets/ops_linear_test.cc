// Matrix products: hand-computed values and finite-difference gradients.
#include "nets/ops_linear.h"

#include <gtest/gtest.h>

#include "nets/ops_basic.h"
#include "tests/nets/gradient_check.h"

namespace ssli::nets {
namespace {

using test::CheckTapeGradients;
using test::RandomMatrix;
using In = std::span<const Var<double>>;

TEST(OpsLinearTest, LinearMatchesHandComputedValues) {
  Tape<double> tape;
  const double x[6] = {1, 2, 3, 4, 5, 6};         // 2 x 3
  const double w[8] = {1, 0, -1, 9, 2, 1, 0, 9};  // 2 x 4: columns 0..2 used, 3 unused
  const double b[2] = {0.5, -0.5};
  Var<double> y = Linear(tape.Constant(2, 3, x), tape.Constant(2, 4, w), tape.Constant(1, 2, b));
  // Row 0: [1 2 3].[1 0 -1] + .5 = -1.5; [1 2 3].[2 1 0] - .5 = 3.5.
  // Row 1: [4 5 6].[1 0 -1] + .5 = -1.5; [4 5 6].[2 1 0] - .5 = 12.5.
  ASSERT_EQ(y.rows(), 2);
  ASSERT_EQ(y.cols(), 2);
  EXPECT_DOUBLE_EQ(y.value(0, 0), -1.5);
  EXPECT_DOUBLE_EQ(y.value(0, 1), 3.5);
  EXPECT_DOUBLE_EQ(y.value(1, 0), -1.5);
  EXPECT_DOUBLE_EQ(y.value(1, 1), 12.5);
  // The window starting at column 1 uses [0 -1 9] and [1 0 9].
  Var<double> x2 = tape.Constant(1, 3, x);
  Var<double> z = Linear(x2, tape.Constant(2, 4, w), Var<double>(), 1);
  EXPECT_DOUBLE_EQ(z.value(0, 0), 0 - 2 + 27);
  EXPECT_DOUBLE_EQ(z.value(0, 1), 1 + 0 + 27);
}

TEST(OpsLinearTest, MatMulAllTransposes) {
  Tape<double> tape;
  const double a[6] = {1, 2, 3, 4, 5, 6};  // 2 x 3
  const double b[6] = {1, 0, 2, 1, 0, 1};  // 3 x 2 (or 2 x 3)
  Var<double> va = tape.Constant(2, 3, a);
  Var<double> vb32 = tape.Constant(3, 2, b);
  Var<double> vb23 = tape.Constant(2, 3, b);
  // a b: [1*1+2*2+3*0, 1*0+2*1+3*1] = [5, 5]; [4+10+0, 0+5+6] = [14, 11].
  Var<double> ab = MatMul(va, vb32);
  EXPECT_DOUBLE_EQ(ab.value(0, 0), 5);
  EXPECT_DOUBLE_EQ(ab.value(0, 1), 5);
  EXPECT_DOUBLE_EQ(ab.value(1, 0), 14);
  EXPECT_DOUBLE_EQ(ab.value(1, 1), 11);
  // a b^T with b as 2 x 3 [[1 0 2] [1 0 1]]: [7, 4; 16, 10].
  Var<double> abt = MatMul(va, vb23, false, true);
  EXPECT_DOUBLE_EQ(abt.value(0, 0), 7);
  EXPECT_DOUBLE_EQ(abt.value(1, 1), 10);
  // a^T b (3 x 3) entry (2, 0) = 3*1 + 6*1 = 9.
  EXPECT_DOUBLE_EQ(MatMul(va, vb23, true, false).value(2, 0), 9);
  // a^T b^T with b as 3 x 2 [[1 0] [2 1] [0 1]]: (3 x 2)(2 x 3); entry (0, 1) =
  // a[0][0] b[1][0] + a[1][0] b[1][1].
  Var<double> atbt = MatMul(va, vb32, true, true);
  EXPECT_EQ(atbt.rows(), 3);
  EXPECT_DOUBLE_EQ(atbt.value(0, 1), 1 * 2 + 4 * 1);
}

TEST(OpsLinearTest, GroupedLinearEqualsSeparateLinears) {
  Tape<double> tape;
  const test::TestMatrix x = RandomMatrix(4, 6, 1), w = RandomMatrix(3 * 2, 2, 2),
                         b = RandomMatrix(1, 6, 3);
  Var<double> vx = tape.Constant(4, 6, x.values.data());
  Var<double> vw = tape.Constant(6, 2, w.values.data());
  Var<double> vb = tape.Constant(1, 6, b.values.data());
  Var<double> y = GroupedLinear(vx, vw, vb, 3);
  for (int g = 0; g < 3; ++g) {
    for (int r = 0; r < 4; ++r) {
      for (int o = 0; o < 2; ++o) {
        double expect = b.values[g * 2 + o];
        for (int i = 0; i < 2; ++i)
          expect += x.values[r * 6 + g * 2 + i] * w.values[(g * 2 + o) * 2 + i];
        EXPECT_NEAR(y.value(r, g * 2 + o), expect, 1e-14);
      }
    }
  }
}

TEST(OpsLinearTest, Gradients) {
  const auto a = RandomMatrix(3, 4, 1), b = RandomMatrix(4, 5, 2), bt = RandomMatrix(5, 4, 3),
             at = RandomMatrix(4, 3, 4);
  EXPECT_TRUE(
      CheckTapeGradients([](Tape<double>*, In in) { return MatMul(in[0], in[1]); }, {a, b}));
  EXPECT_TRUE(CheckTapeGradients(
      [](Tape<double>*, In in) { return MatMul(in[0], in[1], false, true); }, {a, bt}));
  EXPECT_TRUE(CheckTapeGradients(
      [](Tape<double>*, In in) { return MatMul(in[0], in[1], true, false); }, {at, b}));
  EXPECT_TRUE(CheckTapeGradients(
      [](Tape<double>*, In in) { return MatMul(in[0], in[1], true, true); }, {at, bt}));
  const auto x = RandomMatrix(5, 3, 5), w = RandomMatrix(4, 7, 6), bias = RandomMatrix(1, 4, 7);
  EXPECT_TRUE(CheckTapeGradients(
      [](Tape<double>*, In in) { return Linear(in[0], in[1], in[2], 2); }, {x, w, bias}));
  const auto w3 = RandomMatrix(4, 3, 8);
  EXPECT_TRUE(
      CheckTapeGradients([](Tape<double>*, In in) { return Linear(in[0], in[1]); }, {x, w3}));
  const auto xg = RandomMatrix(3, 6, 9), wg = RandomMatrix(9, 2, 10), bg = RandomMatrix(1, 9, 11);
  EXPECT_TRUE(CheckTapeGradients(
      [](Tape<double>*, In in) { return GroupedLinear(in[0], in[1], in[2], 3); }, {xg, wg, bg}));
  // A weight used through two column windows and whole (partial adjoint writes).
  const auto w6 = RandomMatrix(2, 6, 12);
  EXPECT_TRUE(CheckTapeGradients(
      [](Tape<double>*, In in) {
        return Add(Linear(in[0], in[1], Var<double>(), 0), Linear(in[0], in[1], Var<double>(), 3));
      },
      {x, w6}));
}

}  // namespace
}  // namespace ssli::nets
