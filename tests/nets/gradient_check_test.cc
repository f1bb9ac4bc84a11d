// The finite-difference checker itself must reject a wrong gradient.
#include "tests/nets/gradient_check.h"

#include <gtest/gtest.h>

#include "nets/ops_basic.h"

namespace ssli::nets {
namespace {

// y = x^2 element-wise, with a deliberately wrong backward (dx = x instead of 2x).
struct WrongSquareStep final : BackwardStep<double> {
  TensorRecord<double>* x;
  explicit WrongSquareStep(TensorRecord<double>* x) : x(x) {}
  void Backward() override {
    bool acc;
    double* dx = x->tape->AdjointForWrite(x, &acc);
    for (int64_t i = 0; i < x->size; ++i) {
      const double v = this->output->adjoint[i] * x->value[i];
      dx[i] = acc ? dx[i] + v : v;
    }
  }
};

Var<double> WrongSquare(const Var<double>& x) {
  Var<double> y = x.tape()->NewResult(x.rows(), x.cols(), x.requires_grad());
  for (int64_t i = 0; i < x.size(); ++i) y.mutable_value()[i] = x.value()[i] * x.value()[i];
  if (y.requires_grad()) x.tape()->Record<WrongSquareStep>(y, x.record());
  return y;
}

TEST(GradientCheckTest, RejectsAWrongGradientAndAcceptsTheRightOne) {
  const test::TestMatrix x = test::RandomMatrix(2, 3, 5);
  EXPECT_FALSE(test::CheckTapeGradients(
      [](Tape<double>*, std::span<const Var<double>> in) { return WrongSquare(in[0]); }, {x}));
  EXPECT_TRUE(test::CheckTapeGradients(
      [](Tape<double>*, std::span<const Var<double>> in) { return Mul(in[0], in[0]); }, {x}));
}

}  // namespace
}  // namespace ssli::nets
