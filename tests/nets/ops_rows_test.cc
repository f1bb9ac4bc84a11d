// Gathers, scatters (repeated and empty index sets), concatenation, slicing.
#include "nets/ops_rows.h"

#include <gtest/gtest.h>

#include "nets/ops_basic.h"
#include "tests/nets/gradient_check.h"

namespace ssli::nets {
namespace {

using test::CheckTapeGradients;
using test::RandomMatrix;
using In = std::span<const Var<double>>;

TEST(OpsRowsTest, GatherAndScatterWithRepeatedIndices) {
  Tape<double> tape;
  const double x[6] = {1, 2, 3, 4, 5, 6};  // 3 x 2
  const int32_t idx[4] = {2, 0, 2, 2};
  RowIndex index = MakeRowIndex(&tape, idx, 3);
  Var<double> g = GatherRows(tape.Constant(3, 2, x), index);
  ASSERT_EQ(g.rows(), 4);
  const double expect_g[8] = {5, 6, 1, 2, 5, 6, 5, 6};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(g.value()[i], expect_g[i]);
  Var<double> s = ScatterAddRows(g, index);
  ASSERT_EQ(s.rows(), 3);
  // Row 0 gets x0 once, row 1 nothing, row 2 gets x2 three times.
  const double expect_s[6] = {1, 2, 0, 0, 15, 18};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(s.value()[i], expect_s[i]);
}

TEST(OpsRowsTest, EmptyIndexSets) {
  Tape<double> tape;
  RowIndex empty = MakeRowIndex(&tape, std::span<const int32_t>(), 3);
  const double x[6] = {1, 2, 3, 4, 5, 6};
  EXPECT_EQ(GatherRows(tape.Constant(3, 2, x), empty).rows(), 0);
  Var<double> s = ScatterAddRows(tape.Constant(0, 2), empty);
  ASSERT_EQ(s.rows(), 3);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(s.value()[i], 0);
  // No rows at all.
  RowIndex none = MakeRowIndex(&tape, std::span<const int32_t>(), 0);
  EXPECT_EQ(ScatterAddRows(tape.Constant(0, 2), none).size(), 0);
}

TEST(OpsRowsTest, ConcatAndSlice) {
  Tape<double> tape;
  const double a[4] = {1, 2, 3, 4};  // 2 x 2
  const double b[2] = {9, 8};        // 2 x 1
  Var<double> va = tape.Constant(2, 2, a), vb = tape.Constant(2, 1, b);
  Var<double> c = ConcatColumns({va, vb});
  const double expect_c[6] = {1, 2, 9, 3, 4, 8};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(c.value()[i], expect_c[i]);
  Var<double> r = ConcatRows({va, vb.Reshape(1, 2)});
  const double expect_r[6] = {1, 2, 3, 4, 9, 8};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(r.value()[i], expect_r[i]);
  Var<double> sc = SliceColumns(c, 1, 2);
  EXPECT_EQ(sc.value(0, 0), 2);
  EXPECT_EQ(sc.value(1, 1), 8);
  Var<double> sr = SliceRows(r, 1, 2);
  EXPECT_EQ(sr.rows(), 2);
  EXPECT_EQ(sr.value(0, 0), 3);
  EXPECT_EQ(sr.value(1, 1), 8);
}

TEST(OpsRowsTest, Gradients) {
  const auto x = RandomMatrix(5, 3, 1), y = RandomMatrix(7, 3, 2), z = RandomMatrix(5, 2, 3);
  const std::vector<int32_t> repeated = {4, 0, 4, 1, 4, 0, 2};  // row 3 never used
  EXPECT_TRUE(CheckTapeGradients(
      [&](Tape<double>* t, In in) { return GatherRows(in[0], MakeRowIndex(t, repeated, 5)); },
      {x}));
  EXPECT_TRUE(CheckTapeGradients(
      [&](Tape<double>* t, In in) { return ScatterAddRows(in[0], MakeRowIndex(t, repeated, 5)); },
      {y}));
  // Scatter of a gather: the adjoint goes through both with repeated indices.
  EXPECT_TRUE(CheckTapeGradients(
      [&](Tape<double>* t, In in) {
        RowIndex idx = MakeRowIndex(t, repeated, 5);
        return Mul(ScatterAddRows(GatherRows(in[0], idx), idx), in[0]);
      },
      {x}));
  EXPECT_TRUE(CheckTapeGradients(
      [&](Tape<double>* t, In in) {
        return ScatterAddRows(GatherRows(in[0], MakeRowIndex(t, {}, 5)), MakeRowIndex(t, {}, 5));
      },
      {x}));
  EXPECT_TRUE(CheckTapeGradients(
      [](Tape<double>*, In in) {
        return ConcatColumns({in[0], in[1], in[0]});
      },
      {x, z}));
  EXPECT_TRUE(CheckTapeGradients(
      [](Tape<double>*, In in) {
        return ConcatRows({in[0], in[1]});
      },
      {x, y}));
  EXPECT_TRUE(CheckTapeGradients(
      [](Tape<double>*, In in) {
        return Add(SliceColumns(in[0], 1, 2), SliceColumns(in[0], 0, 2));
      },
      {x}));
  EXPECT_TRUE(CheckTapeGradients([](Tape<double>*, In in) { return SliceRows(in[0], 2, 3); }, {y}));
}

}  // namespace
}  // namespace ssli::nets
