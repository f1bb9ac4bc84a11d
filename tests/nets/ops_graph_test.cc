// GraphConv (LaneConv's fused relation GEMM): hand values, a naive edge-loop
// reference across chunk boundaries, and finite-difference gradients.
#include <random>

#include <gtest/gtest.h>

#include "nets/ops_basic.h"
#include "nets/ops_graph.h"
#include "tests/nets/gradient_check.h"

namespace ssli::nets {
namespace {

using test::CheckTapeGradients;
using test::RandomMatrix;
using In = std::span<const Var<double>>;

TEST(OpsGraphTest, HandValues) {
  Tape<double> tape;
  EdgeList r1, r2, empty;
  r1.u = {0, 0};
  r1.v = {1, 2};
  r2.u = {2};
  r2.v = {0};
  const EdgeList* rel[3] = {&r1, &r2, &empty};
  GraphRelations g = MakeGraphRelations(&tape, 3, rel);
  const double x[3] = {1, 2, 3};
  const double w[4] = {1, 10, 100, 1000};  // [W_0 | W_r1 | W_r2 | W_empty], 1 x 4
  Var<double> y = GraphConv(tape.Constant(3, 1, x), tape.Constant(1, 4, w), g);
  EXPECT_EQ(y.value()[0], 1 + 10 * (2 + 3));
  EXPECT_EQ(y.value()[1], 2);
  EXPECT_EQ(y.value()[2], 3 + 100 * 1);
}

EdgeList RandomEdges(int nodes, int edges, std::mt19937_64* rng) {
  EdgeList e;
  for (int i = 0; i < edges; ++i) {
    e.u.push_back(static_cast<int32_t>((*rng)() % nodes));
    e.v.push_back(static_cast<int32_t>((*rng)() % nodes));
  }
  return e;
}

TEST(OpsGraphTest, MatchesEdgeLoopAcrossChunksForwardAndBackward) {
  const int m = 5000, in = 3, out = 2, relations = 3;  // 5000 nodes: three 2048-row chunks
  std::mt19937_64 rng(3);
  std::vector<EdgeList> edges = {RandomEdges(m, 7000, &rng), RandomEdges(m, 300, &rng), EdgeList()};
  const EdgeList* rel[3] = {&edges[0], &edges[1], &edges[2]};
  const auto x = RandomMatrix(m, in, 1), w = RandomMatrix(out, (relations + 1) * in, 2),
             dy = RandomMatrix(m, out, 3);
  std::vector<double> gx(x.values.size(), 0.0), gw(w.values.size(), 0.0);
  Tape<double> tape;
  Var<double> y = GraphConv(tape.Parameter(const_cast<double*>(x.values.data()), gx.data(), m, in),
                            tape.Parameter(const_cast<double*>(w.values.data()), gw.data(), out,
                                           (relations + 1) * in),
                            MakeGraphRelations(&tape, m, rel));
  tape.BackwardFrom(y, dy.values.data());
  // Reference: y_u = W_0 x_u + sum over edges (u <- v) of W_r x_v, and its transpose.
  const int width = (relations + 1) * in;
  std::vector<double> ey(static_cast<size_t>(m) * out, 0.0), egx(gx.size(), 0.0), egw(gw.size(), 0.0);
  auto add_term = [&](int block, int u, int v) {
    for (int o = 0; o < out; ++o) {
      for (int i = 0; i < in; ++i) {
        const double wv = w.values[o * width + block * in + i];
        ey[u * out + o] += wv * x.values[v * in + i];
        egx[v * in + i] += wv * dy.values[u * out + o];
        egw[o * width + block * in + i] += dy.values[u * out + o] * x.values[v * in + i];
      }
    }
  };
  for (int u = 0; u < m; ++u) add_term(0, u, u);
  for (int r = 0; r < relations; ++r) {
    for (int e = 0; e < edges[r].size(); ++e) add_term(r + 1, edges[r].u[e], edges[r].v[e]);
  }
  for (size_t i = 0; i < ey.size(); ++i) ASSERT_NEAR(y.value()[i], ey[i], 1e-12) << i;
  for (size_t i = 0; i < egx.size(); ++i) ASSERT_NEAR(gx[i], egx[i], 1e-12) << i;
  for (size_t i = 0; i < egw.size(); ++i) ASSERT_NEAR(gw[i], egw[i], 1e-9) << i;
}

TEST(OpsGraphTest, Gradients) {
  std::mt19937_64 rng(5);
  std::vector<EdgeList> edges = {RandomEdges(6, 9, &rng), RandomEdges(6, 2, &rng), EdgeList()};
  edges[0].u.push_back(edges[0].u[0]);  // a repeated edge counts twice
  edges[0].v.push_back(edges[0].v[0]);
  const auto x = RandomMatrix(6, 3, 1), w = RandomMatrix(4, 12, 2);
  EXPECT_TRUE(CheckTapeGradients(
      [&](Tape<double>* t, In in) {
        const EdgeList* rel[3] = {&edges[0], &edges[1], &edges[2]};
        return GraphConv(in[0], in[1], MakeGraphRelations(t, 6, rel));
      },
      {x, w}));
  // A graph without nodes.
  const auto none = RandomMatrix(0, 3, 3);
  EXPECT_TRUE(CheckTapeGradients(
      [&](Tape<double>* t, In in) {
        const EdgeList* rel[1] = {&edges[2]};
        return GraphConv(in[0], in[1], MakeGraphRelations(t, 0, rel));
      },
      {none, RandomMatrix(4, 6, 4)}));
}

}  // namespace
}  // namespace ssli::nets
