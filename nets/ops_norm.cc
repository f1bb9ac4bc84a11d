#include "nets/ops_norm.h"

#include "nets/kernels/kernels.h"

namespace ssli::nets {
namespace {

template <typename T>
struct GroupNormStep final : BackwardStep<T> {
  TensorRecord<T>* x;
  TensorRecord<T>* gamma;
  TensorRecord<T>* beta;
  TensorRecord<T>* residual;  // may be null
  const T* xhat;
  const T* inv_std;
  kernels::GroupNormShape shape;
  bool relu;
  GroupNormStep(TensorRecord<T>* x, TensorRecord<T>* gamma, TensorRecord<T>* beta,
                TensorRecord<T>* residual, const T* xhat, const T* inv_std,
                kernels::GroupNormShape shape, bool relu)
      : x(x),
        gamma(gamma),
        beta(beta),
        residual(residual),
        xhat(xhat),
        inv_std(inv_std),
        shape(shape),
        relu(relu) {}
  void Backward() override {
    Tape<T>* tape = x->tape;
    bool acc_x = false, acc_r = false;
    T* dx = tape->AdjointForWrite(x, &acc_x);
    T* dres = residual ? tape->AdjointForWrite(residual, &acc_r) : nullptr;
    T* dgamma = tape->AdjointForAccumulate(gamma);
    T* dbeta = tape->AdjointForAccumulate(beta);
    kernels::GroupNormBackward(shape, this->output->adjoint, this->output->value, xhat, inv_std,
                               gamma->value, relu, dx, acc_x, dres, acc_r, dgamma, dbeta);
  }
};

}  // namespace

template <typename T>
Var<T> GroupNorm(const Var<T>& x, const Var<T>& gamma, const Var<T>& beta,
                 const GroupNormOptions& options, const Var<T>& residual) {
  CHECK(x.valid() && gamma.valid() && beta.valid());
  CHECK(gamma.size() == x.cols() && beta.size() == x.cols())
      << "GroupNorm: " << x.cols() << " channels, gamma " << gamma.size() << ", beta "
      << beta.size();
  CHECK_GT(options.rows_per_sample, 0);
  CHECK_GT(options.groups, 0);
  CHECK(options.rows_per_sample == 1 || options.groups == 1)
      << "GroupNorm: column groups need one row per sample";
  CHECK_EQ(x.rows() % options.rows_per_sample, 0)
      << "GroupNorm: " << x.rows() << " rows in samples of " << options.rows_per_sample;
  CHECK_EQ(x.cols() % options.groups, 0);
  if (residual.valid()) {
    CHECK(residual.rows() == x.rows() && residual.cols() == x.cols())
        << "GroupNorm: residual shape";
  }
  Tape<T>* tape = x.tape();
  const bool grad = x.requires_grad() || gamma.requires_grad() || beta.requires_grad() ||
                    (residual.valid() && residual.requires_grad());
  Var<T> y = tape->NewResult(x.rows(), x.cols(), grad);
  kernels::GroupNormShape shape;
  shape.rows = x.rows();
  shape.cols = x.cols();
  shape.rows_per_sample = options.rows_per_sample;
  shape.groups = options.groups;
  const int64_t blocks = shape.rows / shape.rows_per_sample * shape.groups;
  // The statistics outlive the call only when a backward step needs them;
  // xhat is stored only then.
  T* xhat = y.requires_grad() ? tape->template NewArray<T>(y.size()) : nullptr;
  T* inv_std =
      y.requires_grad() ? tape->template NewArray<T>(blocks) : tape->template Scratch<T>(1, blocks);
  kernels::GroupNormForward(shape, x.value(), gamma.value(), beta.value(),
                            residual.valid() ? residual.value() : nullptr, options.relu,
                            static_cast<T>(options.eps), xhat, inv_std, y.mutable_value());
  if (y.requires_grad()) {
    tape->template Record<GroupNormStep<T>>(y, x.record(), gamma.record(), beta.record(),
                                            residual.valid() ? residual.record() : nullptr, xhat,
                                            inv_std, shape, options.relu);
  }
  return y;
}

template Var<float> GroupNorm(const Var<float>&, const Var<float>&, const Var<float>&,
                              const GroupNormOptions&, const Var<float>&);
template Var<double> GroupNorm(const Var<double>&, const Var<double>&, const Var<double>&,
                               const GroupNormOptions&, const Var<double>&);

}  // namespace ssli::nets
