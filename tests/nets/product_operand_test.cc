// nets/product_operand.h: products through shared operands give kernels::Gemm's
// bits in both precisions, and the bf16 backward of the matrix ops that share
// their adjoint is the product of the bfloat16-rounded operands.
#include "nets/product_operand.h"

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nets/kernels/kernels.h"
#include "nets/ops_linear.h"
#include "tests/nets/bfloat16_testing.h"

namespace ssli::nets {
namespace {

using testing::RoundedToBfloat16;
using testing::SameBits;
using testing::ScopedGemmPrecision;

std::vector<float> Random(int64_t size, unsigned seed) { return testing::RandomFloats(size, seed); }

// dy (m x n) shared by a "dx" product dy w (w n x k) and a "dw" product
// dy^T x (x m x k), with w and x shared or not, plus a thin product (k = 3).
void CheckSharedProductsGiveGemmsBits() {
  const int64_t m = 300, n = 48, k = 40;
  const std::vector<float> dy = Random(m * n, 1), w = Random(n * k, 2), x = Random(m * k, 3);
  std::vector<uint16_t> dy16(m * n), w16(n * k), thin16(n * 3);
  const ProductOperand<float> dy_shared(dy.data(), m, n, n, dy16.data());
  const ProductOperand<float> w_shared(w.data(), n, k, k, w16.data());
  std::vector<float> dx(m * k), dx_want(m * k), dw(n * k), dw_want(n * k);
  for (int pass = 0; pass < 2; ++pass) {  // the second pass reads the rounded copies again
    GemmShared(false, false, m, k, n, 1.0f, dy_shared, w_shared, 0.0f, dx.data(), k);
    GemmShared(true, false, n, k, m, 1.0f, dy_shared, ProductOperand<float>(x.data(), m, k, k),
               0.0f, dw.data(), k);
    kernels::Gemm(false, false, m, k, n, 1.0f, dy.data(), n, w.data(), k, 0.0f, dx_want.data(), k);
    kernels::Gemm(true, false, n, k, m, 1.0f, dy.data(), n, x.data(), k, 0.0f, dw_want.data(), k);
    EXPECT_TRUE(SameBits(dx, dx_want)) << "pass " << pass;
    EXPECT_TRUE(SameBits(dw, dw_want)) << "pass " << pass;
  }
  // k = 3: a thin float32 product in either precision.
  std::vector<float> thin(m * n), thin_want(m * n);
  GemmShared(false, true, m, n, 3, 1.0f, ProductOperand<float>(x.data(), m, 3, k),
             ProductOperand<float>(w.data(), n, 3, k, thin16.data()), 0.0f, thin.data(), n);
  kernels::Gemm(false, true, m, n, 3, 1.0f, x.data(), k, w.data(), k, 0.0f, thin_want.data(), n);
  EXPECT_TRUE(SameBits(thin, thin_want));
}

TEST(ProductOperandTest, SharedFloat32ProductsGiveGemmsBits) {
  ScopedGemmPrecision f32(kernels::GemmPrecision::kFloat32);
  CheckSharedProductsGiveGemmsBits();
}

TEST(ProductOperandTest, SharedBfloat16ProductsGiveGemmsBits) {
  if (!kernels::CpuHasBfloat16()) GTEST_SKIP() << "no native bf16: " << kernels::IsaDescription();
  ScopedGemmPrecision bf16(kernels::GemmPrecision::kBfloat16);
  CheckSharedProductsGiveGemmsBits();
}

// got (m x n) against sum_p bf16(a(i, p)) bf16(b(p, j)) over p < k, summed
// in long double (got differs only by its float32 accumulation order).
template <typename A, typename B>
void ExpectProductOfRounded(const std::vector<float>& got, int m, int n, int k, A a, B b,
                            const std::string& what) {
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      long double want = 0;
      for (int p = 0; p < k; ++p)
        want += static_cast<long double>(RoundedToBfloat16(a(i, p))) * RoundedToBfloat16(b(p, j));
      ASSERT_NEAR(got[i * n + j], want, 2e-5 * (1 + std::abs(static_cast<double>(want))))
          << what << " at " << i << "," << j;
    }
  }
}

// Linear's and MatMul's backward under bf16 (their adjoint rounded once for
// the dx and the dW product): each gradient is the product of the rounded
// operands.
TEST(ProductOperandTest, Bfloat16BackwardMultipliesTheRoundedOperands) {
  if (!kernels::CpuHasBfloat16()) GTEST_SKIP() << "no native bf16: " << kernels::IsaDescription();
  ScopedGemmPrecision bf16(kernels::GemmPrecision::kBfloat16);
  const int rows = 200, in = 40, out = 24;
  std::vector<float> x = Random(rows * in, 4), w = Random(out * in, 5), dy = Random(rows * out, 6);
  for (bool matmul : {false, true}) {
    std::vector<float> dx(rows * in, 0.0f), dw(out * in, 0.0f);
    Tape<float> tape;
    Var<float> xv = tape.Parameter(x.data(), dx.data(), rows, in);
    Var<float> wv = tape.Parameter(w.data(), dw.data(), out, in);
    // y = x w^T either way.
    Var<float> y = matmul ? MatMul(xv, wv, false, true) : Linear(xv, wv);
    tape.BackwardFrom(y, dy.data());
    const std::string op = matmul ? "MatMul" : "Linear";
    // dx = dy w, dw = dy^T x.
    ExpectProductOfRounded(
        dx, rows, in, out, [&](int r, int o) { return dy[r * out + o]; },
        [&](int o, int i) { return w[o * in + i]; }, op + " dx");
    ExpectProductOfRounded(
        dw, out, in, rows, [&](int o, int r) { return dy[r * out + o]; },
        [&](int r, int i) { return x[r * in + i]; }, op + " dw");
  }
}

// FixedBfloat16Weights holds a bf16 copy of the weights while it lives,
// only under bf16 precision.
TEST(ProductOperandTest, FixedBfloat16WeightsHoldACopyOnlyUnderBfloat16) {
  const std::vector<float> w = Random(64, 7);
  {
    ScopedGemmPrecision f32(kernels::GemmPrecision::kFloat32);
    const FixedBfloat16Weights fixed(w.data(), 64);
    EXPECT_EQ(kernels::HeldBfloat16Copy(w.data(), 8, 8, 8), nullptr);
  }
  ScopedGemmPrecision bf16(kernels::GemmPrecision::kBfloat16);
  {
    const FixedBfloat16Weights fixed(w.data(), 64);
    const uint16_t* held = kernels::HeldBfloat16Copy(w.data(), 8, 8, 8);
    ASSERT_NE(held, nullptr);
    std::vector<uint16_t> want(64);
    kernels::RoundToBfloat16(8, 8, w.data(), 8, want.data());
    EXPECT_EQ(std::memcmp(held, want.data(), sizeof(uint16_t) * 64), 0);
  }
  EXPECT_EQ(kernels::HeldBfloat16Copy(w.data(), 8, 8, 8), nullptr);
}

}  // namespace
}  // namespace ssli::nets
