// Loss ops: hand values and gradients.
#include "nets/ops_loss.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/nets/gradient_check.h"

namespace ssli::nets {
namespace {

using test::CheckTapeGradients;
using test::RandomMatrix;
using In = std::span<const Var<double>>;

TEST(OpsLossTest, HandValues) {
  Tape<double> tape;
  const double v[4] = {3, 4, 0, 0};
  Var<double> n = RowNorms(tape.Constant(2, 2, v));
  EXPECT_DOUBLE_EQ(n.value()[0], 5);
  EXPECT_DOUBLE_EQ(n.value()[1], 0);
  const double logits[2] = {0, std::log(3.0)};
  Var<double> s = Softmax(tape.Constant(1, 2, logits));
  EXPECT_NEAR(s.value()[0], 0.25, 1e-15);
  EXPECT_NEAR(s.value()[1], 0.75, 1e-15);
  Var<double> ls = LogSoftmax(tape.Constant(1, 2, logits));
  EXPECT_NEAR(ls.value()[0], std::log(0.25), 1e-15);
  const double x[3] = {0.5, 2, -3}, t[3] = {0, 0, -1};
  Var<double> sl = SmoothL1(tape.Constant(1, 3, x), tape.Constant(1, 3, t), 1.0);
  EXPECT_DOUBLE_EQ(sl.value()[0], 0.125);  // 0.5 * 0.5^2
  EXPECT_DOUBLE_EQ(sl.value()[1], 1.5);    // 2 - 0.5
  EXPECT_DOUBLE_EQ(sl.value()[2], 1.5);
  const double m[6] = {1, 2, 3, 4, 5, 6};
  const int32_t rows[3] = {1, 0, 1}, cols[3] = {2, 0, 0};
  Var<double> p = PickElements(tape.Constant(2, 3, m), rows, cols);
  EXPECT_EQ(p.value()[0], 6);
  EXPECT_EQ(p.value()[1], 1);
  EXPECT_EQ(p.value()[2], 4);
  const double pos[2] = {1, 1}, neg[2] = {0.9, 0.5};
  Var<double> mm = MaxMargin(tape.Constant(2, 1, pos), tape.Constant(2, 1, neg), 0.2);
  EXPECT_NEAR(mm.value()[0], 0.1, 1e-15);
  EXPECT_EQ(mm.value()[1], 0);
}

TEST(OpsLossTest, Gradients) {
  const auto x = RandomMatrix(4, 3, 1, -2, 2), t = RandomMatrix(4, 3, 2, -2, 2);
  EXPECT_TRUE(CheckTapeGradients([](Tape<double>*, In in) { return RowNorms(in[0]); }, {x}));
  EXPECT_TRUE(CheckTapeGradients([](Tape<double>*, In in) { return Softmax(in[0]); }, {x}));
  EXPECT_TRUE(CheckTapeGradients([](Tape<double>*, In in) { return LogSoftmax(in[0]); }, {x}));
  EXPECT_TRUE(
      CheckTapeGradients([](Tape<double>*, In in) { return SmoothL1(in[0], in[1], 0.7); }, {x, t}));
  const std::vector<int32_t> rows = {0, 3, 3, 1}, cols = {2, 0, 0, 1};
  EXPECT_TRUE(CheckTapeGradients(
      [&](Tape<double>*, In in) { return PickElements(in[0], rows, cols); }, {x}));
  const auto a = RandomMatrix(5, 1, 3), b = RandomMatrix(5, 1, 4);
  EXPECT_TRUE(CheckTapeGradients([](Tape<double>*, In in) { return MaxMargin(in[0], in[1], 0.2); },
                                 {a, b}));
}

}  // namespace
}  // namespace ssli::nets
