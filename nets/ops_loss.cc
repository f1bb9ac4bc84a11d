#include "nets/ops_loss.h"

#include <algorithm>
#include <cmath>

#include "nets/ops_basic.h"

namespace ssli::nets {
namespace {

template <typename T>
struct RowNormsStep final : BackwardStep<T> {
  TensorRecord<T>* x;
  int64_t rows, cols;
  RowNormsStep(TensorRecord<T>* x, int64_t rows, int64_t cols) : x(x), rows(rows), cols(cols) {}
  void Backward() override {
    bool acc;
    T* dx = x->tape->AdjointForWrite(x, &acc);
    if (!dx) return;
    for (int64_t r = 0; r < rows; ++r) {
      const T norm = this->output->value[r];
      const T scale = norm > T(0) ? this->output->adjoint[r] / norm : T(0);
      for (int64_t c = 0; c < cols; ++c) {
        const T v = scale * x->value[r * cols + c];
        dx[r * cols + c] = acc ? dx[r * cols + c] + v : v;
      }
    }
  }
};

// Softmax (log = false) or log-softmax (log = true) backward; output holds s or log s.
template <typename T>
struct SoftmaxStep final : BackwardStep<T> {
  TensorRecord<T>* x;
  int64_t rows, cols;
  bool log;
  SoftmaxStep(TensorRecord<T>* x, int64_t rows, int64_t cols, bool log)
      : x(x), rows(rows), cols(cols), log(log) {}
  void Backward() override {
    bool acc;
    T* dx = x->tape->AdjointForWrite(x, &acc);
    if (!dx) return;
    const T* y = this->output->value;
    const T* dy = this->output->adjoint;
    for (int64_t r = 0; r < rows; ++r) {
      const int64_t o = r * cols;
      T s = 0;
      for (int64_t c = 0; c < cols; ++c) s += log ? dy[o + c] : dy[o + c] * y[o + c];
      for (int64_t c = 0; c < cols; ++c) {
        const T v = log ? dy[o + c] - std::exp(y[o + c]) * s : y[o + c] * (dy[o + c] - s);
        dx[o + c] = acc ? dx[o + c] + v : v;
      }
    }
  }
};

template <typename T>
struct SmoothL1Step final : BackwardStep<T> {
  TensorRecord<T>* x;
  TensorRecord<T>* target;
  T beta;
  SmoothL1Step(TensorRecord<T>* x, TensorRecord<T>* target, T beta)
      : x(x), target(target), beta(beta) {}
  T Slope(int64_t i) const {
    const T d = x->value[i] - target->value[i];
    if (std::abs(d) < beta) return d / beta;
    return d > 0 ? T(1) : T(-1);
  }
  void Backward() override {
    const T* dy = this->output->adjoint;
    const int64_t n = this->output->size;
    bool acc;
    if (T* dx = x->tape->AdjointForWrite(x, &acc)) {
      for (int64_t i = 0; i < n; ++i) dx[i] = (acc ? dx[i] : T(0)) + dy[i] * Slope(i);
    }
    if (T* dt = target->tape->AdjointForWrite(target, &acc)) {
      for (int64_t i = 0; i < n; ++i) dt[i] = (acc ? dt[i] : T(0)) - dy[i] * Slope(i);
    }
  }
};

template <typename T>
struct PickStep final : BackwardStep<T> {
  TensorRecord<T>* x;
  const int64_t* flat;  // x element of each pick
  int64_t count;
  PickStep(TensorRecord<T>* x, const int64_t* flat, int64_t count)
      : x(x), flat(flat), count(count) {}
  void Backward() override {
    T* dx = x->tape->AdjointForAccumulate(x);
    if (!dx) return;
    for (int64_t i = 0; i < count; ++i) dx[flat[i]] += this->output->adjoint[i];
  }
};

template <typename T>
Var<T> SoftmaxImpl(const Var<T>& x, bool log) {
  CHECK(x.valid());
  CHECK_GT(x.cols(), 0);
  Tape<T>* tape = x.tape();
  Var<T> y = tape->NewResult(x.rows(), x.cols(), x.requires_grad());
  for (int r = 0; r < x.rows(); ++r) {
    const T* in = x.value() + static_cast<int64_t>(r) * x.cols();
    T* out = y.mutable_value() + static_cast<int64_t>(r) * x.cols();
    const T m = *std::max_element(in, in + x.cols());
    T s = 0;
    for (int c = 0; c < x.cols(); ++c) s += std::exp(in[c] - m);
    const T log_s = std::log(s);
    for (int c = 0; c < x.cols(); ++c) out[c] = log ? in[c] - m - log_s : std::exp(in[c] - m) / s;
  }
  if (y.requires_grad()) {
    tape->template Record<SoftmaxStep<T>>(y, x.record(), x.rows(), x.cols(), log);
  }
  return y;
}

}  // namespace

template <typename T>
Var<T> RowNorms(const Var<T>& x) {
  CHECK(x.valid());
  Tape<T>* tape = x.tape();
  Var<T> y = tape->NewResult(x.rows(), 1, x.requires_grad());
  for (int r = 0; r < x.rows(); ++r) {
    T s = 0;
    for (int c = 0; c < x.cols(); ++c) s += x.value(r, c) * x.value(r, c);
    y.mutable_value()[r] = std::sqrt(s);
  }
  if (y.requires_grad()) tape->template Record<RowNormsStep<T>>(y, x.record(), x.rows(), x.cols());
  return y;
}

template <typename T>
Var<T> Softmax(const Var<T>& x) {
  return SoftmaxImpl(x, false);
}

template <typename T>
Var<T> LogSoftmax(const Var<T>& x) {
  return SoftmaxImpl(x, true);
}

template <typename T>
Var<T> SmoothL1(const Var<T>& x, const Var<T>& target, std::type_identity_t<T> beta) {
  CHECK(x.valid() && target.valid());
  CHECK(x.rows() == target.rows() && x.cols() == target.cols()) << "SmoothL1: shapes differ";
  CHECK_GT(beta, 0);
  Tape<T>* tape = x.tape();
  Var<T> y = tape->NewResult(x.rows(), x.cols(), x.requires_grad() || target.requires_grad());
  for (int64_t i = 0; i < x.size(); ++i) {
    const T d = std::abs(x.value()[i] - target.value()[i]);
    y.mutable_value()[i] = d < beta ? T(0.5) * d * d / beta : d - T(0.5) * beta;
  }
  if (y.requires_grad()) {
    tape->template Record<SmoothL1Step<T>>(y, x.record(), target.record(), static_cast<T>(beta));
  }
  return y;
}

template <typename T>
Var<T> PickElements(const Var<T>& x, std::span<const int32_t> rows, std::span<const int32_t> cols) {
  CHECK(x.valid());
  CHECK_EQ(rows.size(), cols.size())
      << "PickElements: " << rows.size() << " rows, " << cols.size() << " columns";
  Tape<T>* tape = x.tape();
  const int64_t n = static_cast<int64_t>(rows.size());
  Var<T> y = tape->NewResult(static_cast<int>(n), 1, x.requires_grad());
  int64_t* flat = tape->template NewArray<int64_t>(n);
  for (int64_t i = 0; i < n; ++i) {
    CHECK(rows[i] >= 0 && rows[i] < x.rows() && cols[i] >= 0 && cols[i] < x.cols())
        << "PickElements: (" << rows[i] << ", " << cols[i] << ") outside " << x.rows() << "x"
        << x.cols();
    flat[i] = static_cast<int64_t>(rows[i]) * x.cols() + cols[i];
    y.mutable_value()[i] = x.value()[flat[i]];
  }
  if (y.requires_grad()) tape->template Record<PickStep<T>>(y, x.record(), flat, n);
  return y;
}

template <typename T>
Var<T> MaxMargin(const Var<T>& positive, const Var<T>& negative, std::type_identity_t<T> margin) {
  return Relu(AddScalar(Sub(negative, positive), margin));
}

#define SSLI_INSTANTIATE_LOSS_OPS(T)                                                               \
  template Var<T> RowNorms(const Var<T>&);                                                         \
  template Var<T> Softmax(const Var<T>&);                                                          \
  template Var<T> LogSoftmax(const Var<T>&);                                                       \
  template Var<T> SmoothL1<T>(const Var<T>&, const Var<T>&, T);                                    \
  template Var<T> PickElements(const Var<T>&, std::span<const int32_t>, std::span<const int32_t>); \
  template Var<T> MaxMargin<T>(const Var<T>&, const Var<T>&, T);

SSLI_INSTANTIATE_LOSS_OPS(float)
SSLI_INSTANTIATE_LOSS_OPS(double)

}  // namespace ssli::nets
