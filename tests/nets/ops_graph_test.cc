// GraphConv (LaneConv's fused relation GEMM): hand values, a naive edge-loop
// reference across chunk boundaries, and finite-difference gradients.
#include "nets/ops_graph.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nets/kernels/kernels.h"
#include "nets/ops_basic.h"
#include "nets/ops_rows.h"
#include "tests/nets/bfloat16_testing.h"
#include "tests/nets/gradient_check.h"

namespace ssli::nets {
namespace {

using test::CheckTapeGradients;
using test::RandomMatrix;
using In = std::span<const Var<double>>;

TEST(OpsGraphTest, HandValues) {
  Tape<double> tape;
  io::EdgeList r1, r2, empty;
  r1.u = {0, 0};
  r1.v = {1, 2};
  r2.u = {2};
  r2.v = {0};
  const io::EdgeList* rel[3] = {&r1, &r2, &empty};
  GraphRelations g = MakeGraphRelations(&tape, 3, rel);
  const double x[3] = {1, 2, 3};
  const double w[4] = {1, 10, 100, 1000};  // [W_0 | W_r1 | W_r2 | W_empty], 1 x 4
  Var<double> y = GraphConv(tape.Constant(3, 1, x), tape.Constant(1, 4, w), g);
  EXPECT_EQ(y.value()[0], 1 + 10 * (2 + 3));
  EXPECT_EQ(y.value()[1], 2);
  EXPECT_EQ(y.value()[2], 3 + 100 * 1);
}

io::EdgeList RandomEdges(int nodes, int edges, std::mt19937_64* rng) {
  io::EdgeList e;
  for (int i = 0; i < edges; ++i) {
    e.u.push_back(static_cast<int32_t>((*rng)() % nodes));
    e.v.push_back(static_cast<int32_t>((*rng)() % nodes));
  }
  return e;
}

// The edge-loop reference of y = GraphConv(x, w) on m_out outputs and its
// gradients for the output adjoint dy: y_u = W_0 x_u + sum over edges
// (u <- v) of relation r of W_{r+1} x_v, and the transposes.
struct EdgeLoop {
  std::vector<double> y, gx, gw;
};

EdgeLoop EdgeLoopReference(const test::TestMatrix& x, const test::TestMatrix& w,
                           const test::TestMatrix& dy, const std::vector<io::EdgeList>& edges,
                           int m_out, int in, int out) {
  const int width = (static_cast<int>(edges.size()) + 1) * in;
  EdgeLoop ref{std::vector<double>(static_cast<size_t>(m_out) * out, 0.0),
               std::vector<double>(x.values.size(), 0.0),
               std::vector<double>(w.values.size(), 0.0)};
  auto add_term = [&](int block, int u, int v) {
    for (int o = 0; o < out; ++o) {
      for (int i = 0; i < in; ++i) {
        const double wv = w.values[o * width + block * in + i];
        ref.y[u * out + o] += wv * x.values[v * in + i];
        ref.gx[v * in + i] += wv * dy.values[u * out + o];
        ref.gw[o * width + block * in + i] += dy.values[u * out + o] * x.values[v * in + i];
      }
    }
  };
  for (int u = 0; u < m_out; ++u) add_term(0, u, u);
  for (size_t r = 0; r < edges.size(); ++r) {
    for (int e = 0; e < edges[r].size(); ++e) {
      add_term(static_cast<int>(r) + 1, edges[r].u[e], edges[r].v[e]);
    }
  }
  return ref;
}

TEST(OpsGraphTest, MatchesEdgeLoopAcrossChunksForwardAndBackward) {
  const int m = 5000, in = 3, out = 2, relations = 3;  // 5000 nodes: three 2048-row chunks
  std::mt19937_64 rng(3);
  std::vector<io::EdgeList> edges = {RandomEdges(m, 7000, &rng), RandomEdges(m, 300, &rng),
                                     io::EdgeList()};
  const io::EdgeList* rel[3] = {&edges[0], &edges[1], &edges[2]};
  const auto x = RandomMatrix(m, in, 1), w = RandomMatrix(out, (relations + 1) * in, 2),
             dy = RandomMatrix(m, out, 3);
  std::vector<double> gx(x.values.size(), 0.0), gw(w.values.size(), 0.0);
  Tape<double> tape;
  Var<double> y = GraphConv(
      tape.Parameter(const_cast<double*>(x.values.data()), gx.data(), m, in),
      tape.Parameter(const_cast<double*>(w.values.data()), gw.data(), out, (relations + 1) * in),
      MakeGraphRelations(&tape, m, rel));
  tape.BackwardFrom(y, dy.values.data());
  const EdgeLoop ref = EdgeLoopReference(x, w, dy, edges, m, in, out);
  const std::vector<double>& ey = ref.y;
  const std::vector<double>& egx = ref.gx;
  const std::vector<double>& egw = ref.gw;
  for (size_t i = 0; i < ey.size(); ++i) ASSERT_NEAR(y.value()[i], ey[i], 1e-12) << i;
  for (size_t i = 0; i < egx.size(); ++i) ASSERT_NEAR(gx[i], egx[i], 1e-12) << i;
  for (size_t i = 0; i < egw.size(); ++i) ASSERT_NEAR(gw[i], egw[i], 1e-9) << i;
}

TEST(OpsGraphTest, Gradients) {
  std::mt19937_64 rng(5);
  std::vector<io::EdgeList> edges = {RandomEdges(6, 9, &rng), RandomEdges(6, 2, &rng),
                                     io::EdgeList()};
  edges[0].u.push_back(edges[0].u[0]);  // a repeated edge counts twice
  edges[0].v.push_back(edges[0].v[0]);
  const auto x = RandomMatrix(6, 3, 1), w = RandomMatrix(4, 12, 2);
  EXPECT_TRUE(CheckTapeGradients(
      [&](Tape<double>* t, In in) {
        const io::EdgeList* rel[3] = {&edges[0], &edges[1], &edges[2]};
        return GraphConv(in[0], in[1], MakeGraphRelations(t, 6, rel));
      },
      {x, w}));
  // A graph without nodes.
  const auto none = RandomMatrix(0, 3, 3);
  EXPECT_TRUE(CheckTapeGradients(
      [&](Tape<double>* t, In in) {
        const io::EdgeList* rel[1] = {&edges[2]};
        return GraphConv(in[0], in[1], MakeGraphRelations(t, 0, rel));
      },
      {none, RandomMatrix(4, 6, 4)}));
}

// Relations on both sides of kSparseRelationFraction, and forward and
// backward apart: a fan-out (one source, edges into 80 % of the nodes:
// dense forward, sparse backward), a fan-in (80 % of the nodes into one:
// sparse forward, dense backward), a random dense one, a single edge and
// an empty relation. Values and both gradients against the edge loop, and
// the split does not depend on the order of the edges.
TEST(OpsGraphTest, SparseAndDenseRelationsMatchEdgeLoop) {
  const int m = 1200, in = 4, out = 3;  // three chunks
  std::mt19937_64 rng(11);
  std::vector<io::EdgeList> edges(5);
  for (int u = 0; u < m; ++u) {
    if (u % 5 == 0) continue;
    edges[0].u.push_back(u);
    edges[0].v.push_back(7);
    edges[1].u.push_back(m - 3);
    edges[1].v.push_back(u);
  }
  ASSERT_GT(edges[0].size(), kSparseRelationFraction * m);
  edges[2] = RandomEdges(m, 2 * m, &rng);
  edges[3].u = {m - 1};
  edges[3].v = {0};
  const int relations = static_cast<int>(edges.size());
  const int width = (relations + 1) * in;
  const auto x = RandomMatrix(m, in, 21), w = RandomMatrix(out, width, 22),
             dy = RandomMatrix(m, out, 23);
  const EdgeLoop ref = EdgeLoopReference(x, w, dy, edges, m, in, out);
  const std::vector<double>& ey = ref.y;
  const std::vector<double>& egx = ref.gx;
  const std::vector<double>& egw = ref.gw;
  for (const bool reversed_edge_order : {false, true}) {
    std::vector<io::EdgeList> order = edges;
    if (reversed_edge_order) {
      for (io::EdgeList& e : order) {
        std::reverse(e.u.begin(), e.u.end());
        std::reverse(e.v.begin(), e.v.end());
      }
    }
    const io::EdgeList* rel[5] = {&order[0], &order[1], &order[2], &order[3], &order[4]};
    std::vector<double> gx(x.values.size(), 0.0), gw(w.values.size(), 0.0);
    Tape<double> tape;
    const GraphRelations g = MakeGraphRelations(&tape, m, rel);
    // The compact rows: the fan-out reaches 960 targets from 1 source, the
    // fan-in 960 sources into 1 target, the empty relation none.
    EXPECT_EQ(g.relations[0].num_target_rows, 960);
    EXPECT_EQ(g.relations[0].num_source_rows, 1);
    EXPECT_EQ(g.relations[1].num_target_rows, 1);
    EXPECT_EQ(g.relations[1].num_source_rows, 960);
    EXPECT_EQ(g.relations[3].target_rows[0], m - 1);
    EXPECT_EQ(g.relations[4].num_target_rows, 0);
    Var<double> y =
        GraphConv(tape.Parameter(const_cast<double*>(x.values.data()), gx.data(), m, in),
                  tape.Parameter(const_cast<double*>(w.values.data()), gw.data(), out, width), g);
    tape.BackwardFrom(y, dy.values.data());
    for (size_t i = 0; i < ey.size(); ++i) ASSERT_NEAR(y.value()[i], ey[i], 1e-12) << i;
    for (size_t i = 0; i < egx.size(); ++i) ASSERT_NEAR(gx[i], egx[i], 1e-11) << i;
    for (size_t i = 0; i < egw.size(); ++i) ASSERT_NEAR(gw[i], egw[i], 1e-9) << i;
  }
}

// An output adjoint that is zero on most rows (as M2A leaves MapNet's)
// takes the row-sparse backward: both gradients against the edge loop.
TEST(OpsGraphTest, RowSparseAdjointMatchesEdgeLoop) {
  const int m = 1100, in = 3, out = 2, relations = 3;
  std::mt19937_64 rng(41);
  std::vector<io::EdgeList> edges = {RandomEdges(m, 1500, &rng), RandomEdges(m, 40, &rng),
                                     io::EdgeList()};
  const io::EdgeList* rel[3] = {&edges[0], &edges[1], &edges[2]};
  const int width = (relations + 1) * in;
  const auto x = RandomMatrix(m, in, 42), w = RandomMatrix(out, width, 43);
  auto dy = RandomMatrix(m, out, 44);
  for (int u = 0; u < m; ++u) {
    if (u % 3 != 1) std::fill_n(dy.values.begin() + u * out, out, 0.0);  // a third non-zero
  }
  std::vector<double> gx(x.values.size(), 0.0), gw(w.values.size(), 0.0);
  Tape<double> tape;
  const Var<double> xv = tape.Parameter(const_cast<double*>(x.values.data()), gx.data(), m, in);
  const Var<double> y =
      GraphConv(xv, tape.Parameter(const_cast<double*>(w.values.data()), gw.data(), out, width),
                MakeGraphRelations(&tape, m, rel));
  tape.BackwardFrom(y, dy.values.data());
  const EdgeLoop ref = EdgeLoopReference(x, w, dy, edges, m, in, out);
  const std::vector<double>& egx = ref.gx;
  const std::vector<double>& egw = ref.gw;
  for (size_t i = 0; i < egx.size(); ++i) ASSERT_NEAR(gx[i], egx[i], 1e-12) << i;
  for (size_t i = 0; i < egw.size(); ++i) ASSERT_NEAR(gw[i], egw[i], 1e-10) << i;
}

TEST(OpsGraphTest, RowSparseAdjointGradients) {
  // Only 3 of 10 output rows reach the loss, and x also feeds it directly
  // (so the row-sparse dx accumulates onto another contribution).
  std::mt19937_64 rng(51);
  std::vector<io::EdgeList> edges = {RandomEdges(10, 25, &rng), RandomEdges(10, 3, &rng),
                                     io::EdgeList()};
  const auto x = RandomMatrix(10, 2, 52), w = RandomMatrix(2, 8, 53);
  EXPECT_TRUE(CheckTapeGradients(
      [&](Tape<double>* t, In in) {
        const io::EdgeList* rel[3] = {&edges[0], &edges[1], &edges[2]};
        const Var<double> y = GraphConv(in[0], in[1], MakeGraphRelations(t, 10, rel));
        const std::vector<int32_t> rows = {7, 2, 7, 4};
        const RowIndex some = MakeRowIndex(t, rows, 10);
        return Add(GatherRows(y, some), GatherRows(in[0], some));
      },
      {x, w}));
}

TEST(OpsGraphTest, SparseRelationGradients) {
  // 10 nodes: a fan-out from node 2 into 8 of them (dense forward, sparse
  // backward), a fan-in of 8 into node 4 (the reverse), 3 edges with a
  // repeated target and a repeated edge (sparse both ways), an empty one.
  std::vector<io::EdgeList> edges(4);
  for (int u = 0; u < 10; ++u) {
    if (u == 2 || u == 6) continue;
    edges[0].u.push_back(u);
    edges[0].v.push_back(2);
    edges[1].u.push_back(4);
    edges[1].v.push_back(u);
  }
  edges[2].u = {1, 1, 8, 8};
  edges[2].v = {3, 9, 0, 0};
  const auto x = RandomMatrix(10, 3, 31), w = RandomMatrix(2, 15, 32);
  EXPECT_TRUE(CheckTapeGradients(
      [&](Tape<double>* t, In in) {
        const io::EdgeList* rel[4] = {&edges[0], &edges[1], &edges[2], &edges[3]};
        return GraphConv(in[0], in[1], MakeGraphRelations(t, 10, rel));
      },
      {x, w}));
}

// A rectangular graph (outputs = the first m_out of m_in nodes, as MapNet's
// blocks on the rows M2A reads): values and both gradients against the edge
// loop, with a dense and a row-sparse output adjoint, and relations on both
// sides of kSparseRelationFraction.
TEST(OpsGraphTest, RectangularGraphMatchesEdgeLoop) {
  const int m_in = 1500, m_out = 700, in = 3, out = 2;
  std::mt19937_64 rng(61);
  std::vector<io::EdgeList> edges(4);
  for (int e = 0; e < 2 * m_out; ++e) {  // dense: into most of the outputs
    edges[0].u.push_back(static_cast<int32_t>(rng() % m_out));
    edges[0].v.push_back(static_cast<int32_t>(rng() % m_in));
  }
  for (int e = 0; e < 50; ++e) {  // sparse both ways
    edges[1].u.push_back(static_cast<int32_t>(rng() % m_out));
    edges[1].v.push_back(static_cast<int32_t>(m_out + rng() % (m_in - m_out)));
  }
  for (int u = 0; u < m_out; ++u) {  // fan-out from an input-only node
    edges[2].u.push_back(u);
    edges[2].v.push_back(m_in - 1);
  }
  const int relations = static_cast<int>(edges.size());
  const int width = (relations + 1) * in;
  const auto x = RandomMatrix(m_in, in, 62), w = RandomMatrix(out, width, 63);
  for (const bool row_sparse : {false, true}) {
    auto dy = RandomMatrix(m_out, out, 64);
    if (row_sparse) {
      for (int u = 0; u < m_out; ++u) {
        if (u % 4 != 0) std::fill_n(dy.values.begin() + u * out, out, 0.0);
      }
    }
    const EdgeLoop ref = EdgeLoopReference(x, w, dy, edges, m_out, in, out);
    const std::vector<double>& ey = ref.y;
    const std::vector<double>& egx = ref.gx;
    const std::vector<double>& egw = ref.gw;
    const io::EdgeList* rel[4] = {&edges[0], &edges[1], &edges[2], &edges[3]};
    std::vector<double> gx(x.values.size(), 0.0), gw(w.values.size(), 0.0);
    Tape<double> tape;
    const GraphRelations g = MakeGraphRelations(&tape, m_in, m_out, rel);
    const Var<double> y =
        GraphConv(tape.Parameter(const_cast<double*>(x.values.data()), gx.data(), m_in, in),
                  tape.Parameter(const_cast<double*>(w.values.data()), gw.data(), out, width), g);
    ASSERT_EQ(y.rows(), m_out);
    tape.BackwardFrom(y, dy.values.data());
    for (size_t i = 0; i < ey.size(); ++i) ASSERT_NEAR(y.value()[i], ey[i], 1e-12) << i;
    for (size_t i = 0; i < egx.size(); ++i) ASSERT_NEAR(gx[i], egx[i], 1e-11) << row_sparse << i;
    for (size_t i = 0; i < egw.size(); ++i) ASSERT_NEAR(gw[i], egw[i], 1e-9) << row_sparse << i;
  }
}

TEST(OpsGraphTest, RectangularGraphGradients) {
  // 9 inputs, 5 outputs; edges from output and input-only nodes, a repeated
  // edge, an empty relation.
  std::vector<io::EdgeList> edges(3);
  edges[0].u = {0, 0, 2, 4, 4, 1};
  edges[0].v = {8, 3, 6, 0, 0, 7};
  edges[1].u = {3};
  edges[1].v = {5};
  const auto x = RandomMatrix(9, 2, 71), w = RandomMatrix(3, 8, 72);
  EXPECT_TRUE(CheckTapeGradients(
      [&](Tape<double>* t, In in) {
        const io::EdgeList* rel[3] = {&edges[0], &edges[1], &edges[2]};
        return GraphConv(in[0], in[1], MakeGraphRelations(t, 9, 5, rel));
      },
      {x, w}));
}

TEST(OpsGraphDeathTest, RectangularGraphRejectsEdgeIntoNonOutput) {
  Tape<double> tape;
  io::EdgeList e;
  e.u = {3};
  e.v = {0};
  const io::EdgeList* rel[1] = {&e};
  EXPECT_DEATH(MakeGraphRelations(&tape, 5, 3, rel), "outside \\[0, 3\\) <- \\[0, 5\\)");
  EXPECT_DEATH(MakeGraphRelations(&tape, 5, 6, rel), "5 nodes with 6 targets");
}

// Row `row` of A_r src (reversed: of A_r^T src) summed in float in edge
// order, as the gathers sum it (the CSR keeps edges in edge order).
std::vector<float> RelationSum(const io::EdgeList& edges, bool reversed, int row, const float* src,
                               int cols) {
  std::vector<float> sum(cols, 0.0f);
  bool first = true;
  for (int e = 0; e < edges.size(); ++e) {
    if ((reversed ? edges.v[e] : edges.u[e]) != row) continue;
    const float* s = src + static_cast<int64_t>(reversed ? edges.u[e] : edges.v[e]) * cols;
    for (int c = 0; c < cols; ++c) sum[c] = first ? s[c] : sum[c] + s[c];
    first = false;
  }
  return sum;
}

// GraphConv under bf16 (its chunks gathered straight in bfloat16:
// kernels.h's producers) on 1,200 nodes (three chunks, the last partial),
// two dense relations and a sparse one: y, dx and dW are the products of
// the bfloat16-rounded relation sums and weights (summed in long double
// here; the op differs only by its float32 accumulation).
TEST(OpsGraphTest, Bfloat16MultipliesRoundedRelationSums) {
  if (!kernels::CpuHasBfloat16()) GTEST_SKIP() << "no native bf16: " << kernels::IsaDescription();
  testing::ScopedGemmPrecision bf16(kernels::GemmPrecision::kBfloat16);
  const int m = 1200, in = 16, out = 8, relations = 3, width = (relations + 1) * in;
  std::mt19937_64 rng(11);
  const std::vector<io::EdgeList> edges = {RandomEdges(m, 3000, &rng), RandomEdges(m, 2500, &rng),
                                           RandomEdges(m, 100, &rng)};
  const io::EdgeList* rel[relations] = {&edges[0], &edges[1], &edges[2]};
  std::vector<float> x = testing::RandomFloats(m * in, 12),
                     w = testing::RandomFloats(out * width, 13),
                     dy = testing::RandomFloats(m * out, 14);
  std::vector<float> dx(m * in, 0.0f), dw(out * width, 0.0f);
  Tape<float> tape;
  Var<float> y =
      GraphConv(tape.Parameter(x.data(), dx.data(), m, in),
                tape.Parameter(w.data(), dw.data(), out, width), MakeGraphRelations(&tape, m, rel));
  tape.BackwardFrom(y, dy.data());

  // Block j of node v's relation sums [x_v | A_1 x | ...] (reversed: of dy).
  auto block = [&](bool reversed, int v, int j) {
    const float* src = reversed ? dy.data() : x.data();
    const int cols = reversed ? out : in;
    if (j == 0)
      return std::vector<float>(src + static_cast<int64_t>(v) * cols, src + (v + 1) * cols);
    return RelationSum(edges[j - 1], reversed, v, src, cols);
  };
  auto expect_near = [](float got, long double want, const std::string& what) {
    ASSERT_NEAR(got, want, 2e-5 * (1 + std::abs(static_cast<double>(want)))) << what;
  };
  // y_u = sum_j bf16(G_j(u)) bf16(W_j)^T; dx_v = sum_j bf16(H_j(v)) bf16(W_j),
  // H_j the reversed sums of dy; dW_j = sum_v bf16(H_j(v))^T bf16(x_v).
  std::vector<long double> want_dw(out * width, 0.0L);
  for (int v = 0; v < m; ++v) {
    for (int o = 0; o < out; ++o) {
      long double want = 0;
      for (int j = 0; j <= relations; ++j) {
        const std::vector<float> g = block(false, v, j);
        for (int i = 0; i < in; ++i)
          want += static_cast<long double>(testing::RoundedToBfloat16(g[i])) *
                  testing::RoundedToBfloat16(w[o * width + j * in + i]);
      }
      expect_near(y.value()[v * out + o], want, "y " + std::to_string(v) + "," + std::to_string(o));
    }
    std::vector<long double> want_dx(in, 0.0L);
    for (int j = 0; j <= relations; ++j) {
      const std::vector<float> h = block(true, v, j);
      for (int o = 0; o < out; ++o) {
        for (int i = 0; i < in; ++i) {
          want_dx[i] += static_cast<long double>(testing::RoundedToBfloat16(h[o])) *
                        testing::RoundedToBfloat16(w[o * width + j * in + i]);
          want_dw[o * width + j * in + i] +=
              static_cast<long double>(testing::RoundedToBfloat16(h[o])) *
              testing::RoundedToBfloat16(x[v * in + i]);
        }
      }
    }
    for (int i = 0; i < in; ++i)
      expect_near(dx[v * in + i], want_dx[i], "dx " + std::to_string(v) + "," + std::to_string(i));
  }
  for (int e = 0; e < out * width; ++e) expect_near(dw[e], want_dw[e], "dw " + std::to_string(e));
}

}  // namespace
}  // namespace ssli::nets
