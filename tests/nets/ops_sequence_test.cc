// Im2Col1d and Upsample2x in the time-major layout: hand values and gradients.
#include "nets/ops_sequence.h"

#include <gtest/gtest.h>

#include "tests/nets/gradient_check.h"

namespace ssli::nets {
namespace {

using test::CheckTapeGradients;
using test::RandomMatrix;
using In = std::span<const Var<double>>;

TEST(OpsSequenceTest, Im2ColStrideOneAndTwo) {
  Tape<double> tape;
  // Two sequences of 4 steps, 2 channels: channel 0 = 1..4 / 11..14, channel 1 = 10x.
  double x[16];
  for (int n = 0; n < 2; ++n) {
    for (int l = 0; l < 4; ++l) {
      x[(n * 4 + l) * 2 + 0] = 10 * n + l + 1;
      x[(n * 4 + l) * 2 + 1] = 10 * (10 * n + l + 1);
    }
  }
  Var<double> vx = tape.Constant(8, 2, x);
  Var<double> c1 = Im2Col1d(vx, 4, 3, 1, 1);
  ASSERT_EQ(c1.rows(), 8);
  ASSERT_EQ(c1.cols(), 6);
  // Sequence 0, step 0: channel 0 taps [pad, 1, 2], channel 1 taps [pad, 10, 20].
  const double s0l0[6] = {0, 1, 2, 0, 10, 20};
  for (int j = 0; j < 6; ++j) EXPECT_EQ(c1.value(0, j), s0l0[j]);
  // Sequence 1, step 3: [13, 14, pad], [130, 140, pad].
  const double s1l3[6] = {13, 14, 0, 130, 140, 0};
  for (int j = 0; j < 6; ++j) EXPECT_EQ(c1.value(7, j), s1l3[j]);
  Var<double> c2 = Im2Col1d(vx, 4, 3, 2, 1);
  ASSERT_EQ(c2.rows(), 4);  // (4 + 2 - 3) / 2 + 1 = 2 steps per sequence
  const double s0l1[6] = {2, 3, 4, 20, 30, 40};
  for (int j = 0; j < 6; ++j) EXPECT_EQ(c2.value(1, j), s0l1[j]);
  // 1x1, stride 2: steps 0 and 2.
  Var<double> c3 = Im2Col1d(vx, 4, 1, 2, 0);
  ASSERT_EQ(c3.rows(), 4);
  EXPECT_EQ(c3.value(1, 0), 3);
  EXPECT_EQ(c3.value(3, 1), 130);
}

TEST(OpsSequenceTest, UpsampleMatchesPyTorchLinearAlignCornersFalse) {
  Tape<double> tape;
  const double x[3] = {1, 2, 4};
  Var<double> y = Upsample2x(tape.Constant(3, 1, x), 3);
  // src = (j + 0.5) / 2 - 0.5, clamped at 0: 0, .25, .75, 1.25, 1.75, 2.25 -> clamp to 2.
  const double expect[6] = {1, 1.25, 1.75, 2.5, 3.5, 4};
  for (int j = 0; j < 6; ++j) EXPECT_DOUBLE_EQ(y.value()[j], expect[j]);
  // One-step sequences repeat their value.
  const double one[2] = {7, -1};
  Var<double> z = Upsample2x(tape.Constant(2, 1, one), 1);
  EXPECT_EQ(z.value()[0], 7);
  EXPECT_EQ(z.value()[1], 7);
  EXPECT_EQ(z.value()[2], -1);
  EXPECT_EQ(z.value()[3], -1);
}

TEST(OpsSequenceTest, Gradients) {
  const auto x = RandomMatrix(3 * 5, 2, 1);  // 3 sequences of 5 steps
  for (int stride : {1, 2}) {
    EXPECT_TRUE(CheckTapeGradients(
        [stride](Tape<double>*, In in) { return Im2Col1d(in[0], 5, 3, stride, 1); }, {x}));
    EXPECT_TRUE(CheckTapeGradients(
        [stride](Tape<double>*, In in) { return Im2Col1d(in[0], 5, 1, stride, 0); }, {x}));
  }
  EXPECT_TRUE(CheckTapeGradients([](Tape<double>*, In in) { return Upsample2x(in[0], 5); }, {x}));
  const auto one = RandomMatrix(3, 2, 2);
  EXPECT_TRUE(CheckTapeGradients([](Tape<double>*, In in) { return Upsample2x(in[0], 1); }, {one}));
}

}  // namespace
}  // namespace ssli::nets
