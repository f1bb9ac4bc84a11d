// Fused ops for the layer patterns of LaneGCN, so that intermediate products
// are neither stored nor given adjoints:
//
//   NormalizedSum:  y = act(GroupNorm(t_1 + ... + t_n) * gamma + beta + residual)
//   LinearRelu:     y = relu(x W^T + b)
//
// The terms t_i of a NormalizedSum are (up to kMaxSumTerms of)
//   Linear(x, W, c0)              x W[:, c0 : c0 + in]^T      (ops_linear.h)
//   Gather(source, index)         rows of `source` (ops_rows.h)
//   Graph(x, W, relations)        GraphConv(x, W)             (ops_graph.h)
//   Conv(x, W, steps, k, s, p)    Conv1d in the time-major layout (ops_sequence.h)
// all with the output's rows and columns. The sum is normalised in place
// (only the normalised values, the inverse deviations and y are kept), and
// the backward pass runs the GroupNorm backward into scratch memory and
// feeds it straight into every term's backward. The im2col columns of a Conv
// term are recomputed in backward rather than stored.
//
//   SumTerms<float> terms;
//   terms.Linear(d, wc, 0).Gather(query_proj, pairs.agent).Gather(ctx_proj, pairs.context);
//   Var<float> m = NormalizedSum(terms, gamma, beta, {.relu = true});
//   Var<float> h = LinearRelu(offsets, w0, b0);
#pragma once

#include <array>

#include "nets/ops_graph.h"
#include "nets/ops_norm.h"
#include "nets/ops_rows.h"
#include "nets/tape.h"

namespace ssli::nets {

inline constexpr int kMaxSumTerms = 4;

// One term of a NormalizedSum (a POD: it is copied into the backward step).
template <typename T>
struct SumTerm {
  enum class Kind : uint8_t { kLinear, kGather, kGraph, kConv };
  Kind kind = Kind::kLinear;
  TensorRecord<T>* x = nullptr;       // input, or the gathered source
  TensorRecord<T>* weight = nullptr;  // linear, graph, conv
  int x_rows = 0, x_cols = 0;
  int weight_rows = 0, weight_cols = 0;
  int first_col = 0;         // linear: weight column window start
  RowIndex index;            // gather
  GraphRelations relations;  // graph
  int steps = 0, out_steps = 0, kernel = 1, stride = 1, padding = 0;  // conv
};

template <typename T>
class SumTerms {
 public:
  SumTerms& Linear(const Var<T>& x, const Var<T>& weight, int first_weight_col = 0);
  SumTerms& Gather(const Var<T>& source, const RowIndex& index);
  SumTerms& Graph(const Var<T>& x, const Var<T>& weight, const GraphRelations& relations);
  // Conv1d with odd `kernel`, padding (kernel - 1) / 2; x (N*steps, C_in),
  // weight (C_out, C_in*kernel).
  SumTerms& Conv(const Var<T>& x, const Var<T>& weight, int steps, int kernel, int stride);

  int size() const { return count_; }
  const SumTerm<T>& operator[](int i) const { return terms_[i]; }
  // Rows and columns of every term (CHECKed to agree).
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  Tape<T>* tape() const { return tape_; }
  bool requires_grad() const { return requires_grad_; }

 private:
  SumTerm<T>& Add(const Var<T>& x, int rows, int cols);
  std::array<SumTerm<T>, kMaxSumTerms> terms_;
  int count_ = 0;
  int rows_ = -1, cols_ = -1;
  Tape<T>* tape_ = nullptr;
  bool requires_grad_ = false;
};

// gamma, beta: 1 x cols; residual: invalid or rows x cols.
template <typename T>
Var<T> NormalizedSum(const SumTerms<T>& terms, const Var<T>& gamma, const Var<T>& beta,
                     const GroupNormOptions& options = {}, const Var<T>& residual = Var<T>());

// relu(x W^T + b); W (out x in), b (1 x out).
template <typename T>
Var<T> LinearRelu(const Var<T>& x, const Var<T>& weight, const Var<T>& bias);

}  // namespace ssli::nets
