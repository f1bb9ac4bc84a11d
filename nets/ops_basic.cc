#include "nets/ops_basic.h"

#include <cstring>

#include "nets/kernels/kernels.h"

namespace ssli::nets {
namespace {

template <typename T>
void CheckSameShape(const Var<T>& a, const Var<T>& b, const char* op) {
  CHECK(a.valid() && b.valid()) << op << ": invalid input";
  CHECK(a.rows() == b.rows() && a.cols() == b.cols())
      << op << ": shapes " << a.rows() << "x" << a.cols() << " and " << b.rows() << "x" << b.cols();
  CHECK(a.tape() == b.tape()) << op << ": inputs on different tapes";
}

// d(input) (+)= scale * d(output), for the linear ops below.
template <typename T>
void PassScaled(Tape<T>* tape, TensorRecord<T>* input, const T* dy, int64_t n, T scale) {
  bool acc;
  if (T* dx = tape->AdjointForWrite(input, &acc)) kernels::Scale(n, scale, dy, dx, acc);
}

template <typename T>
struct AddStep final : BackwardStep<T> {
  TensorRecord<T>* a;
  TensorRecord<T>* b;
  T sign_b;
  AddStep(TensorRecord<T>* a, TensorRecord<T>* b, T sign_b) : a(a), b(b), sign_b(sign_b) {}
  void Backward() override {
    const T* dy = this->output->adjoint;
    PassScaled(a->tape, a, dy, this->output->size, T(1));
    PassScaled(b->tape, b, dy, this->output->size, sign_b);
  }
};

template <typename T>
struct MulStep final : BackwardStep<T> {
  TensorRecord<T>* a;
  TensorRecord<T>* b;
  MulStep(TensorRecord<T>* a, TensorRecord<T>* b) : a(a), b(b) {}
  void Backward() override {
    const T* dy = this->output->adjoint;
    const int64_t n = this->output->size;
    bool acc;
    if (T* da = a->tape->AdjointForWrite(a, &acc)) {
      for (int64_t i = 0; i < n; ++i) da[i] = (acc ? da[i] : T(0)) + dy[i] * b->value[i];
    }
    if (T* db = b->tape->AdjointForWrite(b, &acc)) {
      for (int64_t i = 0; i < n; ++i) db[i] = (acc ? db[i] : T(0)) + dy[i] * a->value[i];
    }
  }
};

template <typename T>
struct ScaleStep final : BackwardStep<T> {
  TensorRecord<T>* x;
  T scale;
  ScaleStep(TensorRecord<T>* x, T scale) : x(x), scale(scale) {}
  void Backward() override {
    PassScaled(x->tape, x, this->output->adjoint, this->output->size, scale);
  }
};

template <typename T>
struct AddRowVectorStep final : BackwardStep<T> {
  TensorRecord<T>* x;
  TensorRecord<T>* b;
  int64_t rows, cols;
  AddRowVectorStep(TensorRecord<T>* x, TensorRecord<T>* b, int64_t rows, int64_t cols)
      : x(x), b(b), rows(rows), cols(cols) {}
  void Backward() override {
    const T* dy = this->output->adjoint;
    PassScaled(x->tape, x, dy, rows * cols, T(1));
    bool acc;
    if (T* db = b->tape->AdjointForWrite(b, &acc))
      kernels::ColumnSums(rows, cols, dy, cols, db, acc);
  }
};

template <typename T>
struct ReluStep final : BackwardStep<T> {
  TensorRecord<T>* x;
  explicit ReluStep(TensorRecord<T>* x) : x(x) {}
  void Backward() override {
    bool acc;
    if (T* dx = x->tape->AdjointForWrite(x, &acc)) {
      kernels::ReluBackward(this->output->size, this->output->value, this->output->adjoint, dx,
                            acc);
    }
  }
};

template <typename T>
struct SumStep final : BackwardStep<T> {
  TensorRecord<T>* x;
  explicit SumStep(TensorRecord<T>* x) : x(x) {}
  void Backward() override {
    bool acc;
    T* dx = x->tape->AdjointForWrite(x, &acc);
    if (!dx) return;
    const T d = this->output->adjoint[0];
    for (int64_t i = 0; i < x->size; ++i) dx[i] = acc ? dx[i] + d : d;
  }
};

template <typename T>
struct RowSumsStep final : BackwardStep<T> {
  TensorRecord<T>* x;
  int64_t rows, cols;
  RowSumsStep(TensorRecord<T>* x, int64_t rows, int64_t cols) : x(x), rows(rows), cols(cols) {}
  void Backward() override {
    bool acc;
    T* dx = x->tape->AdjointForWrite(x, &acc);
    if (!dx) return;
    const T* dy = this->output->adjoint;
    for (int64_t r = 0; r < rows; ++r) {
      for (int64_t c = 0; c < cols; ++c) {
        T& d = dx[r * cols + c];
        d = acc ? d + dy[r] : dy[r];
      }
    }
  }
};

template <typename T>
Var<T> AddOrSub(const Var<T>& a, const Var<T>& b, T sign_b, const char* op) {
  CheckSameShape(a, b, op);
  Tape<T>* tape = a.tape();
  Var<T> y = tape->NewResult(a.rows(), a.cols(), a.requires_grad() || b.requires_grad());
  if (sign_b > 0) {
    kernels::Add(y.size(), a.value(), b.value(), y.mutable_value());
  } else {
    for (int64_t i = 0; i < y.size(); ++i) y.mutable_value()[i] = a.value()[i] - b.value()[i];
  }
  if (y.requires_grad()) tape->template Record<AddStep<T>>(y, a.record(), b.record(), sign_b);
  return y;
}

}  // namespace

template <typename T>
Var<T> Add(const Var<T>& a, const Var<T>& b) {
  return AddOrSub(a, b, T(1), "Add");
}

template <typename T>
Var<T> Sub(const Var<T>& a, const Var<T>& b) {
  return AddOrSub(a, b, T(-1), "Sub");
}

template <typename T>
Var<T> Mul(const Var<T>& a, const Var<T>& b) {
  CheckSameShape(a, b, "Mul");
  Tape<T>* tape = a.tape();
  Var<T> y = tape->NewResult(a.rows(), a.cols(), a.requires_grad() || b.requires_grad());
  for (int64_t i = 0; i < y.size(); ++i) y.mutable_value()[i] = a.value()[i] * b.value()[i];
  if (y.requires_grad()) tape->template Record<MulStep<T>>(y, a.record(), b.record());
  return y;
}

template <typename T>
Var<T> Scale(const Var<T>& x, std::type_identity_t<T> scale) {
  CHECK(x.valid());
  Tape<T>* tape = x.tape();
  Var<T> y = tape->NewResult(x.rows(), x.cols(), x.requires_grad());
  kernels::Scale(y.size(), scale, x.value(), y.mutable_value(), false);
  if (y.requires_grad()) tape->template Record<ScaleStep<T>>(y, x.record(), scale);
  return y;
}

template <typename T>
Var<T> AddScalar(const Var<T>& x, std::type_identity_t<T> offset) {
  CHECK(x.valid());
  Tape<T>* tape = x.tape();
  Var<T> y = tape->NewResult(x.rows(), x.cols(), x.requires_grad());
  for (int64_t i = 0; i < y.size(); ++i) y.mutable_value()[i] = x.value()[i] + offset;
  if (y.requires_grad()) tape->template Record<ScaleStep<T>>(y, x.record(), T(1));
  return y;
}

template <typename T>
Var<T> AddRowVector(const Var<T>& x, const Var<T>& b) {
  CHECK(x.valid() && b.valid());
  CHECK(b.rows() == 1 && b.cols() == x.cols())
      << "AddRowVector: x " << x.rows() << "x" << x.cols() << ", b " << b.rows() << "x" << b.cols();
  Tape<T>* tape = x.tape();
  Var<T> y = tape->NewResult(x.rows(), x.cols(), x.requires_grad() || b.requires_grad());
  kernels::AddRowVector(x.rows(), x.cols(), x.value(), b.value(), y.mutable_value());
  if (y.requires_grad()) {
    tape->template Record<AddRowVectorStep<T>>(y, x.record(), b.record(), x.rows(), x.cols());
  }
  return y;
}

template <typename T>
Var<T> Relu(const Var<T>& x) {
  CHECK(x.valid());
  Tape<T>* tape = x.tape();
  Var<T> y = tape->NewResult(x.rows(), x.cols(), x.requires_grad());
  kernels::Relu(y.size(), x.value(), y.mutable_value());
  if (y.requires_grad()) tape->template Record<ReluStep<T>>(y, x.record());
  return y;
}

template <typename T>
Var<T> StopGradient(const Var<T>& x) {
  CHECK(x.valid());
  Var<T> y = x.tape()->Constant(x.rows(), x.cols());
  std::memcpy(y.mutable_value(), x.value(), sizeof(T) * x.size());
  return y;
}

template <typename T>
Var<T> Sum(const Var<T>& x) {
  CHECK(x.valid());
  Tape<T>* tape = x.tape();
  Var<T> y = tape->NewResult(1, 1, x.requires_grad());
  T s = 0;
  for (int64_t i = 0; i < x.size(); ++i) s += x.value()[i];
  y.mutable_value()[0] = s;
  if (y.requires_grad()) tape->template Record<SumStep<T>>(y, x.record());
  return y;
}

template <typename T>
Var<T> RowSums(const Var<T>& x) {
  CHECK(x.valid());
  Tape<T>* tape = x.tape();
  Var<T> y = tape->NewResult(x.rows(), 1, x.requires_grad());
  for (int r = 0; r < x.rows(); ++r) {
    T s = 0;
    for (int c = 0; c < x.cols(); ++c) s += x.value(r, c);
    y.mutable_value()[r] = s;
  }
  if (y.requires_grad()) tape->template Record<RowSumsStep<T>>(y, x.record(), x.rows(), x.cols());
  return y;
}

#define SSLI_INSTANTIATE_BASIC_OPS(T)                         \
  template Var<T> Add(const Var<T>&, const Var<T>&);          \
  template Var<T> Sub(const Var<T>&, const Var<T>&);          \
  template Var<T> Mul(const Var<T>&, const Var<T>&);          \
  template Var<T> Scale<T>(const Var<T>&, T);                 \
  template Var<T> AddScalar<T>(const Var<T>&, T);             \
  template Var<T> AddRowVector(const Var<T>&, const Var<T>&); \
  template Var<T> Relu(const Var<T>&);                        \
  template Var<T> StopGradient(const Var<T>&);                \
  template Var<T> Sum(const Var<T>&);                         \
  template Var<T> RowSums(const Var<T>&);

SSLI_INSTANTIATE_BASIC_OPS(float)
SSLI_INSTANTIATE_BASIC_OPS(double)

}  // namespace ssli::nets
