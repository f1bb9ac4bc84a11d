#include "nets/ops_graph.h"

#include <algorithm>
#include <cstring>
#include <type_traits>

#include "nets/graph_conv_compute.h"
#include "nets/kernels/kernels.h"
#include "nets/product_operand.h"

namespace ssli::nets {
namespace internal {
namespace {

// Nodes per chunk: a chunk's [x | A_1 x | ... | A_R x] (512 x 1920 floats,
// 4 MB) stays in cache between the gather and the GEMM (measured best of 256..1024).
constexpr int64_t kChunkRows = 512;
// Relations per GraphRelations the split into dense and sparse ones handles.
constexpr int kMaxRelations = 64;

bool SparseForward(const RelationIndex& ri, int64_t m) {
  return ri.target_rows != nullptr &&
         static_cast<double>(ri.num_target_rows) < kSparseRelationFraction * static_cast<double>(m);
}

bool SparseBackward(const RelationIndex& ri, int64_t m) {
  return ri.source_rows != nullptr &&
         static_cast<double>(ri.num_source_rows) < kSparseRelationFraction * static_cast<double>(m);
}

// The relations of `rel` split by `sparse(ri, m)`: dense ones go to the
// one-GEMM chunks, sparse ones are computed on their compact rows.
struct RelationSplit {
  int dense[kMaxRelations];
  int sparse[kMaxRelations];
  int num_dense = 0;
  int num_sparse = 0;
  int64_t max_sparse_rows = 0;
};

RelationSplit SplitRelations(const GraphRelations& rel, bool backward) {
  CHECK_LE(rel.num_relations, kMaxRelations) << "GraphConv: too many relations";
  RelationSplit split;
  for (int k = 0; k < rel.num_relations; ++k) {
    const RelationIndex& ri = rel.relations[k];
    if (backward ? SparseBackward(ri, rel.num_nodes) : SparseForward(ri, rel.num_targets)) {
      split.sparse[split.num_sparse++] = k;
      split.max_sparse_rows =
          std::max(split.max_sparse_rows, backward ? ri.num_source_rows : ri.num_target_rows);
    } else {
      split.dense[split.num_dense++] = k;
    }
  }
  return split;
}

// Weight block of column block j of the dense GEMM: 0 (the node itself) or
// relation dense[j - 1] + 1.
int64_t DenseBlock(const RelationSplit& split, int j) {
  return j == 0 ? 0 : split.dense[j - 1] + 1;
}

// Rows [r0, r0 + rows) of [x | A_d1 x | ... | A_dn x] for the dense
// relations d (A_r sums over the compressed rows of relation r, reversed:
// over its transpose) into `out` (rows x (n+1)*cols). x has `x_rows` rows;
// the self block of a row past them is zero (reversed on a rectangular
// graph: the input nodes that are not outputs).
template <typename T>
void GatherRelations(const T* x, int64_t x_rows, int64_t cols, const GraphRelations& rel,
                     const RelationSplit& split, bool reversed, int64_t r0, int64_t rows, T* out) {
  const int64_t width = (split.num_dense + 1) * cols;
  for (int64_t r = 0; r < rows; ++r) {
    if (r0 + r < x_rows) {
      std::memcpy(out + r * width, x + (r0 + r) * cols, sizeof(T) * cols);
    } else {
      std::memset(out + r * width, 0, sizeof(T) * cols);
    }
  }
  for (int j = 0; j < split.num_dense; ++j) {
    const RelationIndex& ri = rel.relations[split.dense[j]];
    const int32_t* offsets = reversed ? ri.source_offsets : ri.target_offsets;
    const int32_t* index = reversed ? ri.targets : ri.sources;
    kernels::SegmentSumRows(rows, cols, x, cols, offsets + r0, index, out + (j + 1) * cols, width,
                            false);
  }
}

// GatherRelations written straight in bfloat16 (the same float sums,
// rounded: kernels.h's producers) into `out` (rows x (n+1)*cols, dense),
// for a chunk that only products that round read (product_operand.h).
template <typename T>
void GatherRelationsToBfloat16(const T* x, int64_t x_rows, int64_t cols, const GraphRelations& rel,
                               const RelationSplit& split, bool reversed, int64_t r0, int64_t rows,
                               uint16_t* out) {
  if constexpr (std::is_same_v<T, float>) {
    const int64_t width = (split.num_dense + 1) * cols;
    const int64_t self_rows = std::clamp<int64_t>(x_rows - r0, 0, rows);
    if (self_rows > 0)
      kernels::RoundRowsToBfloat16(self_rows, cols, x + r0 * cols, cols, out, width);
    for (int64_t r = self_rows; r < rows; ++r) {
      std::memset(out + r * width, 0, sizeof(uint16_t) * cols);  // +0.0f in bfloat16
    }
    for (int j = 0; j < split.num_dense; ++j) {
      const RelationIndex& ri = rel.relations[split.dense[j]];
      const int32_t* offsets = reversed ? ri.source_offsets : ri.target_offsets;
      const int32_t* index = reversed ? ri.targets : ri.sources;
      kernels::SegmentSumRowsToBfloat16(rows, cols, x, cols, offsets + r0, index,
                                        out + (j + 1) * cols, width);
    }
  } else {
    LOG(FATAL) << "double operands are never rounded";
  }
}

// kernels::SegmentSumRowsToBfloat16 into a dense rows x cols `out`, for
// float (double operands are never rounded).
template <typename T>
void SegmentSumRowsToBfloat16(int64_t rows, int64_t cols, const T* x, const int32_t* offsets,
                              const int32_t* index, uint16_t* out) {
  if constexpr (std::is_same_v<T, float>) {
    kernels::SegmentSumRowsToBfloat16(rows, cols, x, cols, offsets, index, out, cols);
  } else {
    LOG(FATAL) << "double operands are never rounded";
  }
}

// Rows index[0..n) of x (cols wide) rounded to bfloat16 into a dense n x
// cols `out`: SegmentSumRowsToBfloat16 with one source per row.
template <typename T>
void GatherRowsToBfloat16(int64_t n, int64_t cols, const T* x, const int32_t* index, Tape<T>* tape,
                          uint16_t* out) {
  int32_t* offsets = tape->template NewArray<int32_t>(n + 1);
  for (int64_t i = 0; i <= n; ++i) offsets[i] = static_cast<int32_t>(i);
  SegmentSumRowsToBfloat16(n, cols, x, offsets, index, out);
}

// The rows of dy (m x out) that hold a non-zero value, ascending, into
// `rows`; returns their count.
template <typename T>
int64_t NonZeroRows(const T* dy, int64_t m, int64_t out, int32_t* rows) {
  int64_t n = 0;
  for (int64_t u = 0; u < m; ++u) {
    const T* d = dy + u * out;
    bool zero = true;
    for (int64_t o = 0; o < out && zero; ++o) zero = d[o] == T(0);
    if (!zero) rows[n++] = static_cast<int32_t>(u);
  }
  return n;
}

// GraphConvBackward when only the n rows `rows` of dy are non-zero (e.g. a
// MapNet output that M2A reads near the actors only): with
// X = [x | A_1 x | ... | A_R x] and P = dy W (M x (R+1)*in),
//   dW = dy^T X   and   dx = P_0 + sum_r A_r^T P_r,
// both on the non-zero rows alone (zero rows add nothing).
template <typename T>
void RowSparseBackward(Tape<T>* tape, const T* dy, const T* x, int64_t in, const T* w, int64_t out,
                       const GraphRelations& rel, const int32_t* rows, int64_t n, T* dx,
                       bool accumulate_dx, T* dw) {
  const int64_t m = rel.num_nodes;
  const int64_t width = (rel.num_relations + 1) * in;
  if (dx && !accumulate_dx) std::memset(dx, 0, sizeof(T) * m * in);
  const int64_t chunk_rows = std::min(n, kChunkRows);
  T* dy_rows = tape->template Scratch<T>(0, chunk_rows * out);
  T* gathered = dw ? tape->template Scratch<T>(2, chunk_rows * width) : nullptr;
  T* product = dx ? tape->template Scratch<T>(1, chunk_rows * width) : nullptr;
  for (int64_t c0 = 0; c0 < n; c0 += kChunkRows) {
    const int64_t count = std::min(kChunkRows, n - c0);
    const int32_t* chunk = rows + c0;
    kernels::GatherRows(count, out, dy, out, chunk, dy_rows, out, false);
    if (dw) {
      kernels::GatherRows(count, in, x, in, chunk, gathered, width, false);
      for (int k = 0; k < rel.num_relations; ++k) {
        const RelationIndex& ri = rel.relations[k];
        for (int64_t i = 0; i < count; ++i) {
          T* d = gathered + i * width + (k + 1) * in;
          std::memset(d, 0, sizeof(T) * in);
          for (int32_t e = ri.target_offsets[chunk[i]]; e < ri.target_offsets[chunk[i] + 1]; ++e) {
            const T* src = x + static_cast<int64_t>(ri.sources[e]) * in;
            for (int64_t c = 0; c < in; ++c) d[c] += src[c];
          }
        }
      }
      kernels::Gemm(true, false, out, width, count, T(1), dy_rows, out, gathered, width, T(1), dw,
                    width);
    }
    if (dx) {
      kernels::Gemm(false, false, count, width, out, T(1), dy_rows, out, w, width, T(0), product,
                    width);
      for (int64_t i = 0; i < count; ++i) {
        const T* p = product + i * width;
        T* d = dx + static_cast<int64_t>(chunk[i]) * in;
        for (int64_t c = 0; c < in; ++c) d[c] += p[c];
      }
      for (int k = 0; k < rel.num_relations; ++k) {
        const RelationIndex& ri = rel.relations[k];
        for (int64_t i = 0; i < count; ++i) {
          const T* p = product + i * width + (k + 1) * in;
          for (int32_t e = ri.target_offsets[chunk[i]]; e < ri.target_offsets[chunk[i] + 1]; ++e) {
            T* d = dx + static_cast<int64_t>(ri.sources[e]) * in;
            for (int64_t c = 0; c < in; ++c) d[c] += p[c];
          }
        }
      }
    }
  }
}

}  // namespace

template <typename T>
void GraphConvForward(Tape<T>* tape, const T* x, int64_t in, const T* w, int64_t out,
                      const GraphRelations& relations, T* y, bool accumulate) {
  const int64_t m = relations.num_targets;  // output rows, a prefix of x's
  const int64_t blocks = relations.num_relations + 1;
  const RelationSplit split = SplitRelations(relations, /*backward=*/false);
  const int64_t width = (split.num_dense + 1) * in;
  // Slot 0: the dense relations' weight blocks packed side by side (when
  // some are left out), then the sparse relations' compact rows.
  // When the sparse products round, the compact rows are gathered straight
  // in bfloat16 (as the chunks below), after them.
  const int64_t packed = split.num_sparse > 0 ? out * width : 0;
  const bool sparse_rounds = split.num_sparse > 0 && ProductRoundsToBfloat16<T>(in);
  const int64_t compact = split.max_sparse_rows * (in + out);
  T* slot0 = tape->template Scratch<T>(
      0, packed + compact + (sparse_rounds ? RoundedCopySize<T>(split.max_sparse_rows * in) : 0));
  const T* dense_w = w;
  int64_t ldw = blocks * in;
  if (split.num_sparse > 0) {
    for (int64_t o = 0; o < out; ++o) {
      for (int j = 0; j <= split.num_dense; ++j) {
        std::memcpy(slot0 + o * width + j * in, w + o * blocks * in + DenseBlock(split, j) * in,
                    sizeof(T) * in);
      }
    }
    dense_w = slot0;
    ldw = width;
  }
  // Slot 2: the chunk, then (bf16) the weights rounded once for all chunks
  // and the chunk gathered straight in bfloat16 (product_operand.h), when
  // the product rounds; the float chunk is then left unused.
  const int64_t chunk_size = std::min(m, kChunkRows) * width;
  const int64_t rounded_weight = RoundedCopySize<T>(out * width);
  const bool rounds = ProductRoundsToBfloat16<T>(width);
  T* chunk = tape->template Scratch<T>(
      2, chunk_size + rounded_weight + (rounds ? RoundedCopySize<T>(chunk_size) : 0));
  const ProductOperand<T> weight(dense_w, out, width, ldw, RoundedCopyAfter(chunk, chunk_size));
  uint16_t* chunk16 = RoundedCopyAfter(chunk, chunk_size + rounded_weight);
  for (int64_t r0 = 0; r0 < m; r0 += kChunkRows) {
    const int64_t rows = std::min(kChunkRows, m - r0);
    if (rounds) {
      GatherRelationsToBfloat16(x, m, in, relations, split, /*reversed=*/false, r0, rows, chunk16);
      GemmShared(false, true, rows, out, width, T(1),
                 ProductOperand<T>::Bfloat16Only(chunk16, rows, width), weight, T(accumulate),
                 y + r0 * out, out);
    } else {
      GatherRelations(x, m, in, relations, split, /*reversed=*/false, r0, rows, chunk);
      GemmShared(false, true, rows, out, width, T(1), ProductOperand<T>(chunk, rows, width, width),
                 weight, T(accumulate), y + r0 * out, out);
    }
  }
  // y[u] += (sum_{v in E_r(u)} x[v]) W_{r+1}^T on the u with edges only.
  T* gathered = slot0 + packed;
  T* product = gathered + split.max_sparse_rows * in;
  uint16_t* gathered16 = RoundedCopyAfter(slot0, packed + compact);
  for (int j = 0; j < split.num_sparse; ++j) {
    const int k = split.sparse[j];
    const RelationIndex& ri = relations.relations[k];
    const int64_t n = ri.num_target_rows;
    if (n == 0) continue;
    if (sparse_rounds) {
      SegmentSumRowsToBfloat16(n, in, x, ri.target_row_offsets, ri.sources, gathered16);
    } else {
      kernels::SegmentSumRows(n, in, x, in, ri.target_row_offsets, ri.sources, gathered, in, false);
    }
    const ProductOperand<T> sums = sparse_rounds
                                       ? ProductOperand<T>::Bfloat16Only(gathered16, n, in)
                                       : ProductOperand<T>(gathered, n, in, in);
    GemmShared(false, true, n, out, in, T(1), sums,
               ProductOperand<T>(w + (k + 1) * in, out, in, blocks * in), T(0), product, out);
    kernels::ScatterAddRows(n, out, product, out, ri.target_rows, y, out);
  }
}

template <typename T>
void GraphConvBackward(Tape<T>* tape, const T* dy, const T* x, int64_t in, const T* w, int64_t out,
                       const GraphRelations& relations, T* dx, bool accumulate_dx, T* dw) {
  // With Y = [dy | A_1^T dy | ... | A_R^T dy] (M x (R+1)*out) and the weight
  // blocks stacked by rows, V = [W_0; W_1; ...] ((R+1)*out x in):
  //   dx = Y V   and   dV = Y^T x,
  // so one gather of Y per chunk serves both products (dense relations).
  // A sparse relation r computes Z = (A_r^T dy) on the v with outgoing
  // edges only: dx[v] += Z W_r and dW_r += Z^T x[v].
  const int64_t m = relations.num_nodes;        // rows of x and dx
  const int64_t m_out = relations.num_targets;  // rows of dy
  const int64_t blocks = relations.num_relations + 1;
  if (dx == nullptr && dw == nullptr) return;
  // An adjoint that is zero on most rows costs only its non-zero rows.
  int32_t* nonzero = tape->template NewArray<int32_t>(m_out);
  const int64_t n = NonZeroRows(dy, m_out, out, nonzero);
  if (static_cast<double>(n) < kSparseRelationFraction * static_cast<double>(m_out)) {
    RowSparseBackward(tape, dy, x, in, w, out, relations, nonzero, n, dx, accumulate_dx, dw);
    return;
  }
  const RelationSplit split = SplitRelations(relations, /*backward=*/true);
  const int64_t dense_blocks = split.num_dense + 1;
  const int64_t width = dense_blocks * out;
  const int64_t stacked_size = dx ? dense_blocks * out * in : 0;
  // Slot 1: the stacked dense weights, then the sparse relations' Z, Z W_r
  // and x rows, then (bf16) Z and the x rows gathered straight in bfloat16.
  const int64_t sparse_size = split.max_sparse_rows * (out + 2 * in);
  const int64_t sparse16_size =
      split.num_sparse > 0 ? RoundedCopySize<T>(split.max_sparse_rows * (out + in)) : 0;
  T* slot1 = tape->template Scratch<T>(1, stacked_size + sparse_size + sparse16_size);
  T* stacked = dx ? slot1 : nullptr;
  if (dx) {
    for (int64_t j = 0; j < dense_blocks; ++j) {
      const int64_t k = DenseBlock(split, static_cast<int>(j));
      for (int64_t o = 0; o < out; ++o) {
        std::memcpy(stacked + (j * out + o) * in, w + o * blocks * in + k * in, sizeof(T) * in);
      }
    }
  }
  T* dstacked = dw ? tape->template Scratch<T>(0, dense_blocks * out * in) : nullptr;
  if (dstacked) std::memset(dstacked, 0, sizeof(T) * dense_blocks * out * in);
  // Slot 2: the chunk, then (bf16) the chunk rounded once for its two
  // products and the stacked weights rounded once for all chunks
  // (product_operand.h).
  const int64_t chunk_size = std::min(m, kChunkRows) * width;
  const int64_t rounded_chunk = RoundedCopySize<T>(chunk_size);
  T* chunk = tape->template Scratch<T>(
      2, chunk_size + rounded_chunk + (dx ? RoundedCopySize<T>(width * in) : 0));
  const ProductOperand<T> stacked_weight(stacked, width, in, in,
                                         RoundedCopyAfter(chunk, chunk_size + rounded_chunk));
  for (int64_t r0 = 0; r0 < m; r0 += kChunkRows) {
    const int64_t rows = std::min(kChunkRows, m - r0);
    // When both products round, the chunk is gathered straight in bfloat16.
    const bool rounds = (!dx || ProductRoundsToBfloat16<T>(width)) &&
                        (!dstacked || ProductRoundsToBfloat16<T>(rows));
    uint16_t* chunk16 = RoundedCopyAfter(chunk, chunk_size);
    if (rounds) {
      GatherRelationsToBfloat16(dy, m_out, out, relations, split, /*reversed=*/true, r0, rows,
                                chunk16);
    } else {
      GatherRelations(dy, m_out, out, relations, split, /*reversed=*/true, r0, rows, chunk);
    }
    const ProductOperand<T> gathered = rounds
                                           ? ProductOperand<T>::Bfloat16Only(chunk16, rows, width)
                                           : ProductOperand<T>(chunk, rows, width, width, chunk16);
    if (dx) {
      GemmShared(false, false, rows, in, width, T(1), gathered, stacked_weight, T(accumulate_dx),
                 dx + r0 * in, in);
    }
    if (dstacked) {
      GemmShared(true, false, width, in, rows, T(1), gathered,
                 ProductOperand<T>(x + r0 * in, rows, in, in), T(1), dstacked, in);
    }
  }
  if (dw) {
    for (int64_t j = 0; j < dense_blocks; ++j) {
      const int64_t k = DenseBlock(split, static_cast<int>(j));
      for (int64_t o = 0; o < out; ++o) {
        const T* src = dstacked + (j * out + o) * in;
        T* dst = dw + o * blocks * in + k * in;
        for (int64_t i = 0; i < in; ++i) dst[i] += src[i];
      }
    }
  }
  T* z = slot1 + stacked_size;
  T* z_w = z + split.max_sparse_rows * out;
  T* x_rows = z_w + split.max_sparse_rows * in;
  uint16_t* z16 = RoundedCopyAfter(slot1, stacked_size + sparse_size);
  uint16_t* x_rows16 = z16 + split.max_sparse_rows * out;
  for (int j = 0; j < split.num_sparse; ++j) {
    const int k = split.sparse[j];
    const RelationIndex& ri = relations.relations[k];
    const int64_t n = ri.num_source_rows;
    if (n == 0) continue;
    // When every product that reads them rounds, Z and the x rows are
    // gathered straight in bfloat16 (the same values rounded).
    const bool bf16_only =
        (!dx || ProductRoundsToBfloat16<T>(out)) && (!dw || ProductRoundsToBfloat16<T>(n));
    if (bf16_only) {
      SegmentSumRowsToBfloat16(n, out, dy, ri.source_row_offsets, ri.targets, z16);
    } else {
      kernels::SegmentSumRows(n, out, dy, out, ri.source_row_offsets, ri.targets, z, out, false);
    }
    const ProductOperand<T> z_operand = bf16_only ? ProductOperand<T>::Bfloat16Only(z16, n, out)
                                                  : ProductOperand<T>(z, n, out, out);
    if (dx) {
      GemmShared(false, false, n, in, out, T(1), z_operand,
                 ProductOperand<T>(w + (k + 1) * in, out, in, blocks * in), T(0), z_w, in);
      kernels::ScatterAddRows(n, in, z_w, in, ri.source_rows, dx, in);
    }
    if (dw) {
      if (bf16_only) {
        GatherRowsToBfloat16(n, in, x, ri.source_rows, tape, x_rows16);
      } else {
        kernels::GatherRows(n, in, x, in, ri.source_rows, x_rows, in, false);
      }
      const ProductOperand<T> x_operand = bf16_only
                                              ? ProductOperand<T>::Bfloat16Only(x_rows16, n, in)
                                              : ProductOperand<T>(x_rows, n, in, in);
      GemmShared(true, false, out, in, n, T(1), z_operand, x_operand, T(1), dw + (k + 1) * in,
                 blocks * in);
    }
  }
}

template void GraphConvForward(Tape<float>*, const float*, int64_t, const float*, int64_t,
                               const GraphRelations&, float*, bool);
template void GraphConvForward(Tape<double>*, const double*, int64_t, const double*, int64_t,
                               const GraphRelations&, double*, bool);
template void GraphConvBackward(Tape<float>*, const float*, const float*, int64_t, const float*,
                                int64_t, const GraphRelations&, float*, bool, float*);
template void GraphConvBackward(Tape<double>*, const double*, const double*, int64_t, const double*,
                                int64_t, const GraphRelations&, double*, bool, double*);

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
  // Not memcpy: with no nodes `fill` is null, which memcpy may not be given.
  std::copy_n(offsets, num_nodes, fill);
  for (int64_t e = 0; e < n; ++e) grouped[fill[keys[e]]++] = values[e];
  *offsets_out = offsets;
  *values_out = grouped;
}

// The rows of a CSR (offsets, num_nodes + 1) with a non-empty range,
// ascending, and their offsets (*count + 1; contiguous, as the rows are).
template <typename T>
void BuildCompactRows(Tape<T>* tape, int num_nodes, const int32_t* offsets, int64_t* count,
                      const int32_t** rows_out, const int32_t** offsets_out) {
  int64_t n = 0;
  for (int u = 0; u < num_nodes; ++u) n += offsets[u + 1] > offsets[u];
  int32_t* rows = tape->template NewArray<int32_t>(n);
  int32_t* row_offsets = tape->template NewArray<int32_t>(n + 1);
  int64_t i = 0;
  for (int u = 0; u < num_nodes; ++u) {
    if (offsets[u + 1] == offsets[u]) continue;
    rows[i] = u;
    row_offsets[i] = offsets[u];
    ++i;
  }
  row_offsets[n] = offsets[num_nodes];
  *count = n;
  *rows_out = rows;
  *offsets_out = row_offsets;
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
                                  std::span<const io::EdgeList* const> relations) {
  return MakeGraphRelations(tape, num_nodes, num_nodes, relations);
}

template <typename T>
GraphRelations MakeGraphRelations(Tape<T>* tape, int num_nodes, int num_targets,
                                  std::span<const io::EdgeList* const> relations) {
  CHECK_GE(num_nodes, 0);
  CHECK(num_targets >= 0 && num_targets <= num_nodes)
      << "graph of " << num_nodes << " nodes with " << num_targets << " targets";
  GraphRelations g;
  g.num_nodes = num_nodes;
  g.num_targets = num_targets;
  g.num_relations = static_cast<int>(relations.size());
  RelationIndex* out = tape->template NewArray<RelationIndex>(g.num_relations);
  for (int k = 0; k < g.num_relations; ++k) {
    const io::EdgeList& edges = *relations[k];
    CHECK_EQ(edges.u.size(), edges.v.size()) << "relation " << k << ": u and v sizes differ";
    for (int e = 0; e < edges.size(); ++e) {
      CHECK(edges.u[e] >= 0 && edges.u[e] < num_targets && edges.v[e] >= 0 &&
            edges.v[e] < num_nodes)
          << "relation " << k << " edge " << e << " (" << edges.u[e] << " <- " << edges.v[e]
          << ") outside [0, " << num_targets << ") <- [0, " << num_nodes << ")";
    }
    RelationIndex ri;
    ri.edges = edges.size();
    BuildCsr(tape, num_targets, edges.u, edges.v, &ri.target_offsets, &ri.sources);
    BuildCsr(tape, num_nodes, edges.v, edges.u, &ri.source_offsets, &ri.targets);
    BuildCompactRows(tape, num_targets, ri.target_offsets, &ri.num_target_rows, &ri.target_rows,
                     &ri.target_row_offsets);
    BuildCompactRows(tape, num_nodes, ri.source_offsets, &ri.num_source_rows, &ri.source_rows,
                     &ri.source_row_offsets);
    out[k] = ri;
  }
  g.relations = out;
  return g;
}

template <typename T>
Var<T> GraphConv(const Var<T>& x, const Var<T>& weight, const GraphRelations& relations) {
  CHECK(x.valid() && weight.valid());
  CHECK_EQ(x.rows(), relations.num_nodes)
      << "GraphConv: relations are for " << relations.num_nodes << " nodes";
  const int64_t in = x.cols();
  const int64_t blocks = relations.num_relations + 1;
  CHECK_EQ(weight.cols(), blocks * in) << "GraphConv: weight " << weight.rows() << "x"
                                       << weight.cols() << " for " << blocks << " blocks of " << in;
  const int64_t out = weight.rows();
  Tape<T>* tape = x.tape();
  Var<T> y = tape->NewResult(relations.num_targets, static_cast<int>(out),
                             x.requires_grad() || weight.requires_grad());
  internal::GraphConvForward(tape, x.value(), in, weight.value(), out, relations, y.mutable_value(),
                             false);
  if (y.requires_grad()) {
    tape->template Record<GraphConvStep<T>>(y, x.record(), weight.record(), relations, in, out);
  }
  return y;
}

#define SSLI_INSTANTIATE_GRAPH_OPS(T)                                                              \
  template GraphRelations MakeGraphRelations(Tape<T>*, int, std::span<const io::EdgeList* const>); \
  template GraphRelations MakeGraphRelations(Tape<T>*, int, int,                                   \
                                             std::span<const io::EdgeList* const>);                \
  template Var<T> GraphConv(const Var<T>&, const Var<T>&, const GraphRelations&);

SSLI_INSTANTIATE_GRAPH_OPS(float)
SSLI_INSTANTIATE_GRAPH_OPS(double)

}  // namespace ssli::nets
