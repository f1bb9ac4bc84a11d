// GroupNorm: statistics recomputed independently, fused residual/ReLU, gradients.
#include "nets/ops_norm.h"

#include <cmath>

#include <gtest/gtest.h>

#include "nets/ops_basic.h"
#include "tests/nets/gradient_check.h"

namespace ssli::nets {
namespace {

using test::CheckTapeGradients;
using test::RandomMatrix;
using In = std::span<const Var<double>>;

TEST(OpsNormTest, LayerNormOfOneRowByHand) {
  Tape<double> tape;
  const double x[4] = {1, 2, 3, 6};  // mean 3, biased variance (4 + 1 + 0 + 9) / 4 = 3.5
  const double gamma[4] = {1, 2, 1, 1}, beta[4] = {0, 0, 1, 0};
  Var<double> y =
      GroupNorm(tape.Constant(1, 4, x), tape.Constant(1, 4, gamma), tape.Constant(1, 4, beta));
  const double s = std::sqrt(3.5 + 1e-5);
  EXPECT_NEAR(y.value(0, 0), -2 / s, 1e-15);
  EXPECT_NEAR(y.value(0, 1), 2 * -1 / s, 1e-15);
  EXPECT_NEAR(y.value(0, 2), 1.0, 1e-15);
  EXPECT_NEAR(y.value(0, 3), 3 / s, 1e-15);
}

// Direct evaluation of the definition for one (sample, group) layout.
std::vector<double> ReferenceGroupNorm(const std::vector<double>& x, int rows, int cols,
                                       int rows_per_sample, int groups,
                                       const std::vector<double>& g, const std::vector<double>& b,
                                       const std::vector<double>* res, bool relu) {
  std::vector<double> y(x.size());
  const int gc = cols / groups;
  for (int s = 0; s < rows / rows_per_sample; ++s) {
    for (int grp = 0; grp < groups; ++grp) {
      double sum = 0, sq = 0;
      int n = 0;
      for (int r = s * rows_per_sample; r < (s + 1) * rows_per_sample; ++r) {
        for (int c = grp * gc; c < (grp + 1) * gc; ++c) sum += x[r * cols + c], ++n;
      }
      const double mean = sum / n;
      for (int r = s * rows_per_sample; r < (s + 1) * rows_per_sample; ++r) {
        for (int c = grp * gc; c < (grp + 1) * gc; ++c) sq += std::pow(x[r * cols + c] - mean, 2);
      }
      const double inv = 1 / std::sqrt(sq / n + 1e-5);
      for (int r = s * rows_per_sample; r < (s + 1) * rows_per_sample; ++r) {
        for (int c = grp * gc; c < (grp + 1) * gc; ++c) {
          const int i = r * cols + c;
          double v = (x[i] - mean) * inv * g[c] + b[c] + (res ? (*res)[i] : 0.0);
          y[i] = relu ? std::max(v, 0.0) : v;
        }
      }
    }
  }
  return y;
}

TEST(OpsNormTest, MatchesDefinitionForSamplesOfRowsAndColumnGroups) {
  const auto x = RandomMatrix(6, 8, 1, -3, 3), g = RandomMatrix(1, 8, 2), b = RandomMatrix(1, 8, 3),
             res = RandomMatrix(6, 8, 4);
  struct Case {
    int rows_per_sample, groups;
    bool relu, residual;
  };
  for (const Case c : {Case{1, 1, false, false}, Case{3, 1, true, true}, Case{1, 4, true, false},
                       Case{2, 1, false, true}}) {
    Tape<double> tape;
    GroupNormOptions options;
    options.rows_per_sample = c.rows_per_sample;
    options.groups = c.groups;
    options.relu = c.relu;
    Var<double> vres = c.residual ? tape.Constant(6, 8, res.values.data()) : Var<double>();
    Var<double> y =
        GroupNorm(tape.Constant(6, 8, x.values.data()), tape.Constant(1, 8, g.values.data()),
                  tape.Constant(1, 8, b.values.data()), options, vres);
    const auto expect = ReferenceGroupNorm(x.values, 6, 8, c.rows_per_sample, c.groups, g.values,
                                           b.values, c.residual ? &res.values : nullptr, c.relu);
    for (int i = 0; i < 48; ++i) EXPECT_NEAR(y.value()[i], expect[i], 1e-13) << i;
  }
}

TEST(OpsNormTest, Gradients) {
  const auto x = RandomMatrix(6, 8, 11, -2, 2), g = RandomMatrix(1, 8, 12, 0.5, 1.5),
             b = RandomMatrix(1, 8, 13), res = RandomMatrix(6, 8, 14);
  for (int rows_per_sample : {1, 3}) {
    for (bool relu : {false, true}) {
      GroupNormOptions o;
      o.rows_per_sample = rows_per_sample;
      o.relu = relu;
      EXPECT_TRUE(CheckTapeGradients(
          [o](Tape<double>*, In in) { return GroupNorm(in[0], in[1], in[2], o, in[3]); },
          {x, g, b, res}))
          << "rows_per_sample " << rows_per_sample << " relu " << relu;
      EXPECT_TRUE(CheckTapeGradients(
          [o](Tape<double>*, In in) { return GroupNorm(in[0], in[1], in[2], o); }, {x, g, b}));
    }
  }
  GroupNormOptions grouped;
  grouped.groups = 2;
  grouped.relu = true;
  EXPECT_TRUE(CheckTapeGradients(
      [grouped](Tape<double>*, In in) { return GroupNorm(in[0], in[1], in[2], grouped); },
      {x, g, b}));
}

TEST(OpsNormTest, FloatMatchesDouble) {
  const auto x = RandomMatrix(40, 128, 21, -3, 3), g = RandomMatrix(1, 128, 22),
             b = RandomMatrix(1, 128, 23);
  Tape<double> td;
  Tape<float> tf;
  GroupNormOptions o;
  o.rows_per_sample = 20;
  o.relu = true;
  Var<double> yd =
      GroupNorm(td.Constant(40, 128, x.values.data()), td.Constant(1, 128, g.values.data()),
                td.Constant(1, 128, b.values.data()), o);
  Var<float> yf =
      GroupNorm(tf.Constant(40, 128, x.values.data()), tf.Constant(1, 128, g.values.data()),
                tf.Constant(1, 128, b.values.data()), o);
  for (int64_t i = 0; i < yd.size(); ++i) EXPECT_NEAR(yf.value()[i], yd.value()[i], 2e-5);
}

}  // namespace
}  // namespace ssli::nets
