#include "nets/ops_fused.h"

#include <cstring>
#include <type_traits>

#include "nets/graph_conv_compute.h"
#include "nets/kernels/kernels.h"
#include "nets/ops_sequence.h"
#include "nets/product_operand.h"

namespace ssli::nets {
namespace {

// Scratch slots: 0..2 belong to the terms (im2col columns, graph chunks),
// 3 holds d(sum) during backward.
constexpr int kColumnsSlot = 0;
constexpr int kColumnGradientSlot = 1;
constexpr int kSumGradientSlot = 3;

// The Conv1d columns of conv term `t` (rows x x_cols*kernel, Im2Col1d) in
// scratch, for a product that rounds them when `rounds`: then written
// straight in bfloat16 (kernels.h's producers), else in T.
template <typename T>
ProductOperand<T> ColumnsOperand(Tape<T>* tape, const SumTerm<T>& t, int64_t rows, bool rounds) {
  const int64_t sequences = t.x_rows / t.steps;
  const int64_t width = static_cast<int64_t>(t.x_cols) * t.kernel;
  if constexpr (std::is_same_v<T, float>) {
    if (rounds) {
      uint16_t* columns = RoundedCopyAfter(
          tape->template Scratch<T>(kColumnsSlot, RoundedCopySize<T>(rows * width)), 0);
      kernels::Im2Col1dToBfloat16(sequences, t.steps, t.x_cols, t.kernel, t.stride, t.padding,
                                  t.out_steps, t.x->value, columns);
      return ProductOperand<T>::Bfloat16Only(columns, rows, width);
    }
  }
  T* columns = tape->template Scratch<T>(kColumnsSlot, rows * width);
  kernels::Im2Col1d(sequences, t.steps, t.x_cols, t.kernel, t.stride, t.padding, t.out_steps,
                    t.x->value, columns);
  return ProductOperand<T>(columns, rows, width, width);
}

// out (rows x cols) (+)= the term's value.
template <typename T>
void ForwardTerm(Tape<T>* tape, const SumTerm<T>& t, int64_t rows, int64_t cols, T* out,
                 bool accumulate) {
  using Kind = typename SumTerm<T>::Kind;
  switch (t.kind) {
    case Kind::kLinear:
      kernels::Gemm(false, true, rows, cols, t.x_cols, T(1), t.x->value, t.x_cols,
                    t.weight->value + t.first_col, t.weight_cols, T(accumulate), out, cols);
      break;
    case Kind::kGather:
      kernels::GatherRows(rows, cols, t.x->value, cols, t.index.index, out, cols, accumulate);
      break;
    case Kind::kGraph:
      internal::GraphConvForward(tape, t.x->value, t.x_cols, t.weight->value, cols, t.relations,
                                 out, accumulate);
      break;
    case Kind::kConv: {
      const int64_t width = static_cast<int64_t>(t.x_cols) * t.kernel;
      const ProductOperand<T> weight(t.weight->value, cols, width, width);
      if (t.kernel == 1 && t.stride == 1) {
        GemmShared(false, true, rows, cols, width, T(1),
                   ProductOperand<T>(t.x->value, rows, width, width), weight, T(accumulate), out,
                   cols);
      } else {
        GemmShared(false, true, rows, cols, width, T(1),
                   ColumnsOperand(tape, t, rows, ProductRoundsToBfloat16<T>(width)), weight,
                   T(accumulate), out, cols);
      }
      break;
    }
  }
}

// The term's adjoints from d(sum) `dz` (rows x cols), which every term's
// products share (product_operand.h).
template <typename T>
void BackwardTerm(Tape<T>* tape, const SumTerm<T>& t, int64_t rows, int64_t cols,
                  const ProductOperand<T>& dz) {
  using Kind = typename SumTerm<T>::Kind;
  bool acc = false;
  switch (t.kind) {
    case Kind::kLinear: {
      if (T* dx = tape->AdjointForWrite(t.x, &acc)) {
        GemmShared(false, false, rows, t.x_cols, cols, T(1), dz,
                   ProductOperand<T>(t.weight->value + t.first_col, cols, t.x_cols, t.weight_cols),
                   T(acc), dx, t.x_cols);
      }
      if (T* dw = tape->AdjointForAccumulate(t.weight)) {
        GemmShared(true, false, cols, t.x_cols, rows, T(1), dz,
                   ProductOperand<T>(t.x->value, rows, t.x_cols, t.x_cols), T(1), dw + t.first_col,
                   t.weight_cols);
      }
      break;
    }
    case Kind::kGather:
      if (T* dx = tape->AdjointForWrite(t.x, &acc)) {
        kernels::SegmentSumRows(t.index.num_rows, cols, dz.values(), cols, t.index.inverse_offsets,
                                t.index.inverse_positions, dx, cols, acc);
      }
      break;
    case Kind::kGraph: {
      T* dx = tape->AdjointForWrite(t.x, &acc);
      T* dw = tape->AdjointForAccumulate(t.weight);
      internal::GraphConvBackward(tape, dz.values(), t.x->value, t.x_cols, t.weight->value, cols,
                                  t.relations, dx, acc, dw);
      break;
    }
    case Kind::kConv: {
      const int64_t sequences = t.x_rows / t.steps;
      const int64_t out_steps = t.out_steps;
      const int64_t width = static_cast<int64_t>(t.x_cols) * t.kernel;
      const bool direct = t.kernel == 1 && t.stride == 1;
      T* dw = tape->AdjointForAccumulate(t.weight);
      if (dw) {
        GemmShared(true, false, cols, width, rows, T(1), dz,
                   direct ? ProductOperand<T>(t.x->value, rows, width, width)
                          : ColumnsOperand(tape, t, rows, ProductRoundsToBfloat16<T>(rows)),
                   T(1), dw, width);
      }
      if (T* dx = tape->AdjointForWrite(t.x, &acc)) {
        const ProductOperand<T> weight(t.weight->value, cols, width, width);
        if (direct) {
          GemmShared(false, false, rows, width, cols, T(1), dz, weight, T(acc), dx, width);
        } else {
          T* dcolumns = tape->template Scratch<T>(kColumnGradientSlot, rows * width);
          GemmShared(false, false, rows, width, cols, T(1), dz, weight, T(0), dcolumns, width);
          kernels::Col2Im1d(sequences, t.steps, t.x_cols, t.kernel, t.stride, t.padding, out_steps,
                            dcolumns, dx, acc);
        }
      }
      break;
    }
  }
}

template <typename T>
struct NormalizedSumStep final : BackwardStep<T> {
  std::array<SumTerm<T>, kMaxSumTerms> terms;
  int count;
  TensorRecord<T>* gamma;
  TensorRecord<T>* beta;
  TensorRecord<T>* residual;  // may be null
  const T* xhat;
  const T* inv_std;
  kernels::GroupNormShape shape;
  bool relu;
  NormalizedSumStep(const std::array<SumTerm<T>, kMaxSumTerms>& terms, int count,
                    TensorRecord<T>* gamma, TensorRecord<T>* beta, TensorRecord<T>* residual,
                    const T* xhat, const T* inv_std, kernels::GroupNormShape shape, bool relu)
      : terms(terms),
        count(count),
        gamma(gamma),
        beta(beta),
        residual(residual),
        xhat(xhat),
        inv_std(inv_std),
        shape(shape),
        relu(relu) {}
  void Backward() override {
    Tape<T>* tape = gamma->tape;
    const int64_t n = shape.rows * shape.cols;
    bool any_term = false;
    for (int i = 0; i < count; ++i) {
      any_term = any_term || terms[i].x->requires_grad ||
                 (terms[i].weight && terms[i].weight->requires_grad);
    }
    // dz, then (bf16) its copy rounded once for every term's products.
    T* dz =
        any_term ? tape->template Scratch<T>(kSumGradientSlot, n + RoundedCopySize<T>(n)) : nullptr;
    bool acc_r = false;
    T* dres = residual ? tape->AdjointForWrite(residual, &acc_r) : nullptr;
    kernels::GroupNormBackward(shape, this->output->adjoint, this->output->value, xhat, inv_std,
                               gamma->value, relu, dz, false, dres, acc_r,
                               tape->AdjointForAccumulate(gamma), tape->AdjointForAccumulate(beta));
    if (!dz) return;
    const ProductOperand<T> dz_operand(dz, shape.rows, shape.cols, shape.cols,
                                       RoundedCopyAfter(dz, n));
    for (int i = 0; i < count; ++i)
      BackwardTerm(tape, terms[i], shape.rows, shape.cols, dz_operand);
  }
};

template <typename T>
struct LinearReluStep final : BackwardStep<T> {
  TensorRecord<T>* x;
  TensorRecord<T>* w;
  TensorRecord<T>* b;
  int64_t rows, in, out;
  LinearReluStep(TensorRecord<T>* x, TensorRecord<T>* w, TensorRecord<T>* b, int64_t rows,
                 int64_t in, int64_t out)
      : x(x), w(w), b(b), rows(rows), in(in), out(out) {}
  void Backward() override {
    Tape<T>* tape = x->tape;
    // dz, then (bf16) its copy rounded once for both products.
    T* dz =
        tape->template Scratch<T>(kSumGradientSlot, rows * out + RoundedCopySize<T>(rows * out));
    kernels::ReluBackward(rows * out, this->output->value, this->output->adjoint, dz, false);
    bool acc;
    const ProductOperand<T> dz_operand(dz, rows, out, out, RoundedCopyAfter(dz, rows * out));
    if (T* dx = tape->AdjointForWrite(x, &acc)) {
      GemmShared(false, false, rows, in, out, T(1), dz_operand,
                 ProductOperand<T>(w->value, out, in, in), T(acc), dx, in);
    }
    if (T* dw = tape->AdjointForAccumulate(w)) {
      GemmShared(true, false, out, in, rows, T(1), dz_operand,
                 ProductOperand<T>(x->value, rows, in, in), T(1), dw, in);
    }
    if (T* db = tape->AdjointForAccumulate(b)) kernels::ColumnSums(rows, out, dz, out, db, true);
  }
};

}  // namespace

template <typename T>
SumTerm<T>& SumTerms<T>::Add(const Var<T>& x, int rows, int cols) {
  CHECK(x.valid());
  CHECK_LT(count_, kMaxSumTerms) << "NormalizedSum: at most " << kMaxSumTerms << " terms";
  if (count_ == 0) {
    rows_ = rows;
    cols_ = cols;
    tape_ = x.tape();
  }
  CHECK(rows == rows_ && cols == cols_) << "NormalizedSum: term " << count_ << " is " << rows << "x"
                                        << cols << ", the first " << rows_ << "x" << cols_;
  CHECK(x.tape() == tape_) << "NormalizedSum: terms on different tapes";
  SumTerm<T>& t = terms_[count_++];
  t = SumTerm<T>();
  t.x = x.record();
  t.x_rows = x.rows();
  t.x_cols = x.cols();
  requires_grad_ = requires_grad_ || x.requires_grad();
  return t;
}

template <typename T>
SumTerms<T>& SumTerms<T>::Linear(const Var<T>& x, const Var<T>& weight, int first_weight_col) {
  CHECK(weight.valid());
  CHECK(first_weight_col >= 0 && first_weight_col + x.cols() <= weight.cols())
      << "NormalizedSum: input width " << x.cols() << " from column " << first_weight_col
      << " of a " << weight.rows() << "x" << weight.cols() << " weight";
  SumTerm<T>& t = Add(x, x.rows(), weight.rows());
  t.kind = SumTerm<T>::Kind::kLinear;
  t.weight = weight.record();
  t.weight_rows = weight.rows();
  t.weight_cols = weight.cols();
  t.first_col = first_weight_col;
  requires_grad_ = requires_grad_ || weight.requires_grad();
  return *this;
}

template <typename T>
SumTerms<T>& SumTerms<T>::Gather(const Var<T>& source, const RowIndex& index) {
  CHECK_EQ(source.rows(), index.num_rows)
      << "NormalizedSum: index is for " << index.num_rows << " rows, source has " << source.rows();
  SumTerm<T>& t = Add(source, static_cast<int>(index.size), source.cols());
  t.kind = SumTerm<T>::Kind::kGather;
  t.index = index;
  return *this;
}

template <typename T>
SumTerms<T>& SumTerms<T>::Graph(const Var<T>& x, const Var<T>& weight,
                                const GraphRelations& relations) {
  CHECK(weight.valid());
  CHECK_EQ(x.rows(), relations.num_nodes);
  CHECK_EQ(weight.cols(), (relations.num_relations + 1) * x.cols());
  SumTerm<T>& t = Add(x, relations.num_targets, weight.rows());
  t.kind = SumTerm<T>::Kind::kGraph;
  t.weight = weight.record();
  t.weight_rows = weight.rows();
  t.weight_cols = weight.cols();
  t.relations = relations;
  requires_grad_ = requires_grad_ || weight.requires_grad();
  return *this;
}

template <typename T>
SumTerms<T>& SumTerms<T>::Conv(const Var<T>& x, const Var<T>& weight, int steps, int kernel,
                               int stride) {
  CHECK(weight.valid());
  CHECK(steps > 0 && kernel > 0 && kernel % 2 == 1 && stride > 0);
  CHECK_EQ(x.rows() % steps, 0) << "NormalizedSum: " << x.rows() << " rows, " << steps << " steps";
  CHECK_EQ(weight.cols(), x.cols() * kernel)
      << "NormalizedSum: conv weight " << weight.rows() << "x" << weight.cols();
  const int padding = (kernel - 1) / 2;
  const int out_steps = ConvOutputSteps(steps, kernel, stride, padding);
  SumTerm<T>& t = Add(x, x.rows() / steps * out_steps, weight.rows());
  t.kind = SumTerm<T>::Kind::kConv;
  t.weight = weight.record();
  t.weight_rows = weight.rows();
  t.weight_cols = weight.cols();
  t.steps = steps;
  t.out_steps = out_steps;
  t.kernel = kernel;
  t.stride = stride;
  t.padding = padding;
  requires_grad_ = requires_grad_ || weight.requires_grad();
  return *this;
}

template <typename T>
Var<T> NormalizedSum(const SumTerms<T>& terms, const Var<T>& gamma, const Var<T>& beta,
                     const GroupNormOptions& options, const Var<T>& residual) {
  CHECK_GT(terms.size(), 0) << "NormalizedSum of nothing";
  CHECK(gamma.valid() && beta.valid());
  const int rows = terms.rows(), cols = terms.cols();
  CHECK(gamma.size() == cols && beta.size() == cols)
      << "NormalizedSum: " << cols << " channels, gamma " << gamma.size();
  CHECK(options.rows_per_sample > 0 && options.groups > 0);
  CHECK(options.rows_per_sample == 1 || options.groups == 1);
  CHECK_EQ(rows % options.rows_per_sample, 0)
      << "NormalizedSum: " << rows << " rows in samples of " << options.rows_per_sample;
  CHECK_EQ(cols % options.groups, 0);
  if (residual.valid()) {
    CHECK(residual.rows() == rows && residual.cols() == cols) << "NormalizedSum: residual shape";
  }
  Tape<T>* tape = terms.tape();
  const bool grad = terms.requires_grad() || gamma.requires_grad() || beta.requires_grad() ||
                    (residual.valid() && residual.requires_grad());
  Var<T> y = tape->NewResult(rows, cols, grad);
  const int64_t n = static_cast<int64_t>(rows) * cols;
  kernels::GroupNormShape shape;
  shape.rows = rows;
  shape.cols = cols;
  shape.rows_per_sample = options.rows_per_sample;
  shape.groups = options.groups;
  const int64_t blocks = shape.rows / shape.rows_per_sample * shape.groups;
  // The sum is normalised in place: its buffer becomes xhat.
  T* sum = y.requires_grad() ? tape->template NewArray<T>(n)
                             : tape->template Scratch<T>(kSumGradientSlot, n);
  T* inv_std = y.requires_grad() ? tape->template NewArray<T>(blocks)
                                 : tape->template Scratch<T>(kColumnGradientSlot, blocks);
  for (int i = 0; i < terms.size(); ++i) ForwardTerm(tape, terms[i], rows, cols, sum, i > 0);
  // xhat is stored (in place) only for a backward step.
  kernels::GroupNormForward(shape, sum, gamma.value(), beta.value(),
                            residual.valid() ? residual.value() : nullptr, options.relu,
                            static_cast<T>(options.eps), y.requires_grad() ? sum : nullptr, inv_std,
                            y.mutable_value());
  if (y.requires_grad()) {
    std::array<SumTerm<T>, kMaxSumTerms> copy;
    for (int i = 0; i < terms.size(); ++i) copy[i] = terms[i];
    tape->template Record<NormalizedSumStep<T>>(
        y, copy, terms.size(), gamma.record(), beta.record(),
        residual.valid() ? residual.record() : nullptr, sum, inv_std, shape, options.relu);
  }
  return y;
}

template <typename T>
Var<T> LinearRelu(const Var<T>& x, const Var<T>& weight, const Var<T>& bias) {
  CHECK(x.valid() && weight.valid() && bias.valid());
  CHECK_EQ(weight.cols(), x.cols()) << "LinearRelu: weight " << weight.rows() << "x"
                                    << weight.cols() << " for " << x.cols() << " inputs";
  CHECK(bias.rows() == 1 && bias.cols() == weight.rows());
  Tape<T>* tape = x.tape();
  const int out = weight.rows();
  Var<T> y = tape->NewResult(x.rows(), out,
                             x.requires_grad() || weight.requires_grad() || bias.requires_grad());
  kernels::LinearBiasRelu(x.rows(), out, x.cols(), x.value(), weight.value(), bias.value(),
                          y.mutable_value());
  if (y.requires_grad()) {
    tape->template Record<LinearReluStep<T>>(y, x.record(), weight.record(), bias.record(),
                                             x.rows(), x.cols(), out);
  }
  return y;
}

template class SumTerms<float>;
template class SumTerms<double>;
template Var<float> NormalizedSum(const SumTerms<float>&, const Var<float>&, const Var<float>&,
                                  const GroupNormOptions&, const Var<float>&);
template Var<double> NormalizedSum(const SumTerms<double>&, const Var<double>&, const Var<double>&,
                                   const GroupNormOptions&, const Var<double>&);
template Var<float> LinearRelu(const Var<float>&, const Var<float>&, const Var<float>&);
template Var<double> LinearRelu(const Var<double>&, const Var<double>&, const Var<double>&);

}  // namespace ssli::nets
