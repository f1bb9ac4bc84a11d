#include "nets/ops_graph.h"

#include <algorithm>
#include <cstring>

#include "nets/graph_conv_compute.h"
#include "nets/kernels/kernels.h"

namespace ssli::nets {
namespace internal {
namespace {

// Nodes per chunk: a chunk's [x | A_1 x | ... | A_R x] (512 x 1920 floats,
// 4 MB) stays in cache between the gather and the GEMM (measured best of 256..1024).
constexpr int64_t kChunkRows = 512;

// Rows [r0, r0 + rows) of [x | A_1 x | ... | A_R x] (A_r sums over the
// compressed rows of relation r, reversed: over its transpose) into `out`
// (rows x (R+1)*cols).
template <typename T>
void GatherRelations(const T* x, int64_t cols, const GraphRelations& rel, bool reversed,
                     int64_t r0, int64_t rows, T* out) {
  const int64_t width = (rel.num_relations + 1) * cols;
  for (int64_t r = 0; r < rows; ++r) {
    std::memcpy(out + r * width, x + (r0 + r) * cols, sizeof(T) * cols);
  }
  for (int k = 0; k < rel.num_relations; ++k) {
    const RelationIndex& ri = rel.relations[k];
    const int32_t* offsets = reversed ? ri.source_offsets : ri.target_offsets;
    const int32_t* index = reversed ? ri.targets : ri.sources;
    kernels::SegmentSumRows(rows, cols, x, cols, offsets + r0, index, out + (k + 1) * cols, width,
                            false);
  }
}

}  // namespace

template <typename T>
void GraphConvForward(Tape<T>* tape, const T* x, int64_t in, const T* w, int64_t out,
                      const GraphRelations& relations, T* y, bool accumulate) {
  const int64_t m = relations.num_nodes;
  const int64_t blocks = relations.num_relations + 1;
  T* chunk = tape->template Scratch<T>(2, std::min(m, kChunkRows) * blocks * in);
  for (int64_t r0 = 0; r0 < m; r0 += kChunkRows) {
    const int64_t rows = std::min(kChunkRows, m - r0);
    GatherRelations(x, in, relations, /*reversed=*/false, r0, rows, chunk);
    kernels::Gemm(false, true, rows, out, blocks * in, T(1), chunk, blocks * in, w, blocks * in,
                  T(accumulate), y + r0 * out, out);
  }
}

template <typename T>
void GraphConvBackward(Tape<T>* tape, const T* dy, const T* x, int64_t in, const T* w,
                       int64_t out, const GraphRelations& relations, T* dx, bool accumulate_dx,
                       T* dw) {
  // With Y = [dy | A_1^T dy | ... | A_R^T dy] (M x (R+1)*out) and the weight
  // blocks stacked by rows, V = [W_0; W_1; ...] ((R+1)*out x in):
  //   dx = Y V   and   dV = Y^T x,
  // so one gather of Y per chunk serves both products.
  const int64_t m = relations.num_nodes;
  const int64_t blocks = relations.num_relations + 1;
  if (dx == nullptr && dw == nullptr) return;
  T* stacked = nullptr;
  if (dx) {
    stacked = tape->template Scratch<T>(1, blocks * out * in);
    for (int64_t k = 0; k < blocks; ++k) {
      for (int64_t o = 0; o < out; ++o) {
        std::memcpy(stacked + (k * out + o) * in, w + o * blocks * in + k * in, sizeof(T) * in);
      }
    }
  }
  T* dstacked = dw ? tape->template Scratch<T>(0, blocks * out * in) : nullptr;
  if (dstacked) std::memset(dstacked, 0, sizeof(T) * blocks * out * in);
  T* chunk = tape->template Scratch<T>(2, std::min(m, kChunkRows) * blocks * out);
  for (int64_t r0 = 0; r0 < m; r0 += kChunkRows) {
    const int64_t rows = std::min(kChunkRows, m - r0);
    GatherRelations(dy, out, relations, /*reversed=*/true, r0, rows, chunk);
    if (dx) {
      kernels::Gemm(false, false, rows, in, blocks * out, T(1), chunk, blocks * out, stacked, in,
                    T(accumulate_dx), dx + r0 * in, in);
    }
    if (dstacked) {
      kernels::Gemm(true, false, blocks * out, in, rows, T(1), chunk, blocks * out, x + r0 * in, in,
                    T(1), dstacked, in);
    }
  }
  if (dw) {
    for (int64_t k = 0; k < blocks; ++k) {
      for (int64_t o = 0; o < out; ++o) {
        const T* src = dstacked + (k * out + o) * in;
        T* dst = dw + o * blocks * in + k * in;
        for (int64_t i = 0; i < in; ++i) dst[i] += src[i];
      }
    }
  }
}

template void GraphConvForward(Tape<float>*, const float*, int64_t, const float*, int64_t,
                               const GraphRelations&, float*, bool);
template void GraphConvForward(Tape<double>*, const double*, int64_t, const double*, int64_t,
                               const GraphRelations&, double*, bool);
template void GraphConvBackward(Tape<float>*, const float*, const float*, int64_t, const float*,
                                int64_t, const GraphRelations&, float*, bool, float*);
template void GraphConvBackward(Tape<double>*, const double*, const double*, int64_t,
                                const double*, int64_t, const GraphRelations&, double*, bool,
                                double*);

}  // namespace internal

namespace {

// Counting sort of `keys` into CSR form: offsets (num_nodes+1) and, grouped
// by key in edge order, the matching `values`.
template <typename T>
void BuildCsr(Tape<T>* tape, int num_nodes, const std::vector<int32_t>& keys,
              const std::vector<int32_t>& values, const int32_t** offsets_out,
              const int32_t** values_out) {
  const int64_t n = static_cast<int64_t>(keys.size());
  int32_t* offsets = tape->template NewArray<int32_t>(num_nodes + 1);
  int32_t* grouped = tape->template NewArray<int32_t>(n);
  std::memset(offsets, 0, sizeof(int32_t) * (num_nodes + 1));
  for (int64_t e = 0; e < n; ++e) ++offsets[keys[e] + 1];
  for (int k = 0; k < num_nodes; ++k) offsets[k + 1] += offsets[k];
  int32_t* fill = tape->template Scratch<int32_t>(0, num_nodes);
  std::memcpy(fill, offsets, sizeof(int32_t) * num_nodes);
  for (int64_t e = 0; e < n; ++e) grouped[fill[keys[e]]++] = values[e];
  *offsets_out = offsets;
  *values_out = grouped;
}

template <typename T>
struct GraphConvStep final : BackwardStep<T> {
  TensorRecord<T>* x;
  TensorRecord<T>* w;
  GraphRelations rel;
  int64_t in, out;
  GraphConvStep(TensorRecord<T>* x, TensorRecord<T>* w, const GraphRelations& rel, int64_t in,
                int64_t out)
      : x(x), w(w), rel(rel), in(in), out(out) {}
  void Backward() override {
    Tape<T>* tape = x->tape;
    bool acc_x = false;
    T* dx = tape->AdjointForWrite(x, &acc_x);
    T* dw = tape->AdjointForAccumulate(w);
    internal::GraphConvBackward(tape, this->output->adjoint, x->value, in, w->value, out, rel, dx,
                                acc_x, dw);
  }
};

}  // namespace

template <typename T>
GraphRelations MakeGraphRelations(Tape<T>* tape, int num_nodes,
                                  std::span<const EdgeList* const> relations) {
  CHECK_GE(num_nodes, 0);
  GraphRelations g;
  g.num_nodes = num_nodes;
  g.num_relations = static_cast<int>(relations.size());
  RelationIndex* out = tape->template NewArray<RelationIndex>(g.num_relations);
  for (int k = 0; k < g.num_relations; ++k) {
    const EdgeList& edges = *relations[k];
    CHECK_EQ(edges.u.size(), edges.v.size()) << "relation " << k << ": u and v sizes differ";
    for (int e = 0; e < edges.size(); ++e) {
      CHECK(edges.u[e] >= 0 && edges.u[e] < num_nodes && edges.v[e] >= 0 &&
            edges.v[e] < num_nodes)
          << "relation " << k << " edge " << e << " (" << edges.u[e] << " <- " << edges.v[e]
          << ") outside [0, " << num_nodes << ")";
    }
    RelationIndex ri;
    ri.edges = edges.size();
    BuildCsr(tape, num_nodes, edges.u, edges.v, &ri.target_offsets, &ri.sources);
    BuildCsr(tape, num_nodes, edges.v, edges.u, &ri.source_offsets, &ri.targets);
    out[k] = ri;
  }
  g.relations = out;
  return g;
}

template <typename T>
Var<T> GraphConv(const Var<T>& x, const Var<T>& weight, const GraphRelations& relations) {
  CHECK(x.valid() && weight.valid());
  CHECK_EQ(x.rows(), relations.num_nodes) << "GraphConv: relations are for "
                                          << relations.num_nodes << " nodes";
  const int64_t in = x.cols();
  const int64_t blocks = relations.num_relations + 1;
  CHECK_EQ(weight.cols(), blocks * in) << "GraphConv: weight " << weight.rows() << "x"
                                       << weight.cols() << " for " << blocks << " blocks of " << in;
  const int64_t out = weight.rows();
  Tape<T>* tape = x.tape();
  Var<T> y = tape->NewResult(x.rows(), static_cast<int>(out),
                             x.requires_grad() || weight.requires_grad());
  internal::GraphConvForward(tape, x.value(), in, weight.value(), out, relations,
                             y.mutable_value(), false);
  if (y.requires_grad()) {
    tape->template Record<GraphConvStep<T>>(y, x.record(), weight.record(), relations, in, out);
  }
  return y;
}

#define SSLI_INSTANTIATE_GRAPH_OPS(T)                                                         \
  template GraphRelations MakeGraphRelations(Tape<T>*, int, std::span<const EdgeList* const>); \
  template Var<T> GraphConv(const Var<T>&, const Var<T>&, const GraphRelations&);

SSLI_INSTANTIATE_GRAPH_OPS(float)
SSLI_INSTANTIATE_GRAPH_OPS(double)

}  // namespace ssli::nets
