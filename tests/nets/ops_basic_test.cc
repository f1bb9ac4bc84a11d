// Element-wise ops: values worked out by hand, gradients against finite differences.
#include "nets/ops_basic.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "tests/nets/gradient_check.h"

namespace ssli::nets {
namespace {

using test::CheckTapeGradients;
using test::RandomMatrix;
using test::TestMatrix;
using In = std::span<const Var<double>>;

TEST(OpsBasicTest, ForwardValues) {
  Tape<double> tape;
  const double a[6] = {1, -2, 3, -4, 5, 0};
  const double b[6] = {2, 2, -1, 0.5, 1, 7};
  const double bias[3] = {10, 20, 30};
  Var<double> x = tape.Constant(2, 3, a);
  Var<double> y = tape.Constant(2, 3, b);
  const double add[6] = {3, 0, 2, -3.5, 6, 7};
  const double sub[6] = {-1, -4, 4, -4.5, 4, -7};
  const double mul[6] = {2, -4, -3, -2, 5, 0};
  const double relu[6] = {1, 0, 3, 0, 5, 0};
  const double row[6] = {11, 18, 33, 6, 25, 30};
  for (int i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(Add(x, y).value()[i], add[i]);
    EXPECT_DOUBLE_EQ(Sub(x, y).value()[i], sub[i]);
    EXPECT_DOUBLE_EQ(Mul(x, y).value()[i], mul[i]);
    EXPECT_DOUBLE_EQ(Relu(x).value()[i], relu[i]);
    EXPECT_DOUBLE_EQ(Scale(x, -2.0).value()[i], -2 * a[i]);
    EXPECT_DOUBLE_EQ(AddScalar(x, 0.5).value()[i], a[i] + 0.5);
    EXPECT_DOUBLE_EQ(AddRowVector(x, tape.Constant(1, 3, bias)).value()[i], row[i]);
  }
  EXPECT_DOUBLE_EQ(Sum(x).value()[0], 3);
  Var<double> rs = RowSums(x);
  EXPECT_EQ(rs.rows(), 2);
  EXPECT_DOUBLE_EQ(rs.value()[0], 2);
  EXPECT_DOUBLE_EQ(rs.value()[1], 1);
}

TEST(OpsBasicTest, Gradients) {
  const TestMatrix a = RandomMatrix(3, 4, 1), b = RandomMatrix(3, 4, 2),
                   bias = RandomMatrix(1, 4, 3);
  EXPECT_TRUE(CheckTapeGradients([](Tape<double>*, In in) { return Add(in[0], in[1]); }, {a, b}));
  EXPECT_TRUE(CheckTapeGradients([](Tape<double>*, In in) { return Sub(in[0], in[1]); }, {a, b}));
  EXPECT_TRUE(CheckTapeGradients([](Tape<double>*, In in) { return Mul(in[0], in[1]); }, {a, b}));
  EXPECT_TRUE(CheckTapeGradients([](Tape<double>*, In in) { return Scale(in[0], 1.7); }, {a}));
  EXPECT_TRUE(CheckTapeGradients([](Tape<double>*, In in) { return AddScalar(in[0], 1.7); }, {a}));
  EXPECT_TRUE(CheckTapeGradients([](Tape<double>*, In in) { return AddRowVector(in[0], in[1]); },
                                 {a, bias}));
  EXPECT_TRUE(CheckTapeGradients([](Tape<double>*, In in) { return Relu(in[0]); }, {a}));
  EXPECT_TRUE(CheckTapeGradients([](Tape<double>*, In in) { return Sum(Mul(in[0], in[0])); }, {a}));
  EXPECT_TRUE(
      CheckTapeGradients([](Tape<double>*, In in) { return RowSums(Mul(in[0], in[1])); }, {a, b}));
  // The same input used twice inside one op and across ops.
  EXPECT_TRUE(CheckTapeGradients(
      [](Tape<double>*, In in) { return Mul(Add(in[0], in[0]), Relu(in[0])); }, {a}));
}

TEST(OpsBasicTest, ReluGradientIsZeroBelowAndOneAbove) {
  Tape<double> tape;
  double v[3] = {-1, 0.5, 2}, g[3] = {0, 0, 0};
  tape.Backward(Sum(Relu(tape.Parameter(v, g, 1, 3))));
  EXPECT_EQ(g[0], 0);
  EXPECT_EQ(g[1], 1);
  EXPECT_EQ(g[2], 1);
}

// ReLU must not hide a diverged value: NaN in, NaN out (as torch.relu), in
// float (the training type) and double; -0 and +inf keep max(x, 0).
template <typename T>
void ExpectReluPropagatesNan() {
  Tape<T> tape;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const T inf = std::numeric_limits<T>::infinity();
  // Long enough for the vectorised loop and its remainder.
  std::vector<T> x(37, T(-1));
  x[0] = nan;
  x[5] = T(2);
  x[17] = -nan;
  x[33] = inf;
  x[34] = -inf;
  x[35] = T(-0.0);
  x[36] = nan;
  const Var<T> y = Relu(tape.Constant(1, static_cast<int>(x.size()), x.data()));
  for (size_t i = 0; i < x.size(); ++i) {
    if (std::isnan(x[i])) {
      EXPECT_TRUE(std::isnan(y.value()[i])) << i << ": " << y.value()[i];
    } else {
      EXPECT_EQ(y.value()[i], x[i] > T(0) ? x[i] : T(0)) << i;
    }
  }
}

TEST(OpsBasicTest, ReluPropagatesNan) {
  ExpectReluPropagatesNan<float>();
  ExpectReluPropagatesNan<double>();
}

}  // namespace
}  // namespace ssli::nets
