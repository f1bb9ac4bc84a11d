// kernels::Gemm against a plain triple loop, for every path it dispatches to:
// the thin products (k <= kThinGemmMaxK, thin_gemm.h), oneDNN for float
// (dnnl_sgemm; the bf16 matmul on bfloat16-rounded operands) and Eigen for
// double; all transposes, strided operands, alpha, beta. And GemmBfloat16,
// the same bf16 product on operands rounded once for several products.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "nets/kernels/kernels.h"
#include "tests/nets/bfloat16_testing.h"

namespace ssli::nets {
namespace {

using testing::RoundedToBfloat16;
using testing::ScopedGemmPrecision;

struct Shape {
  int64_t m, n, k;
};

// op(X)_rc of a row-major X with leading dimension ld.
template <typename T>
T At(const std::vector<T>& x, int64_t ld, bool trans, int64_t r, int64_t c) {
  return trans ? x[c * ld + r] : x[r * ld + c];
}

// Identity, or the operand rounding of GemmPrecision::kBfloat16 for the
// products that take it (k > kThinGemmMaxK).
template <typename T>
T AsMultiplied(T x, bool bfloat16) {
  if constexpr (std::is_same_v<T, float>) {
    if (bfloat16) return RoundedToBfloat16(x);
  }
  return x;
}

template <typename T>
void CheckAgainstLoop(bool trans_a, bool trans_b, Shape s, T alpha, T beta, T tolerance,
                      bool bfloat16 = false) {
  const bool rounded = bfloat16 && s.k > 4;
  std::mt19937 rng(static_cast<unsigned>(s.m * 131 + s.n * 17 + s.k + trans_a * 2 + trans_b));
  std::uniform_real_distribution<T> uniform(-1, 1);
  // Stored shapes with a few padding columns each, so strides are exercised.
  const int64_t a_rows = trans_a ? s.k : s.m, a_cols = trans_a ? s.m : s.k;
  const int64_t b_rows = trans_b ? s.n : s.k, b_cols = trans_b ? s.k : s.n;
  const int64_t lda = a_cols + 3, ldb = b_cols + 2, ldc = s.n + 5;
  std::vector<T> a(a_rows * lda), b(b_rows * ldb), c(s.m * ldc);
  for (T& v : a) v = uniform(rng);
  for (T& v : b) v = uniform(rng);
  // beta == 0 must never read C: fill it with NaN then.
  for (T& v : c) v = beta == T(0) ? std::numeric_limits<T>::quiet_NaN() : uniform(rng);
  std::vector<T> expected = c;
  for (int64_t i = 0; i < s.m; ++i) {
    for (int64_t j = 0; j < s.n; ++j) {
      long double sum = 0;
      for (int64_t p = 0; p < s.k; ++p)
        sum += static_cast<long double>(AsMultiplied(At(a, lda, trans_a, i, p), rounded)) *
               AsMultiplied(At(b, ldb, trans_b, p, j), rounded);
      const long double old = beta == T(0) ? 0 : static_cast<long double>(beta) * c[i * ldc + j];
      expected[i * ldc + j] = static_cast<T>(alpha * sum + old);
    }
  }
  kernels::Gemm(trans_a, trans_b, s.m, s.n, s.k, alpha, a.data(), lda, b.data(), ldb, beta,
                c.data(), ldc);
  for (int64_t i = 0; i < s.m; ++i) {
    for (int64_t j = 0; j < ldc; ++j) {
      const T got = c[i * ldc + j], want = expected[i * ldc + j];
      if (j >= s.n) {  // padding: untouched
        if (std::isnan(want)) {
          EXPECT_TRUE(std::isnan(got)) << "padding written at " << i << "," << j;
        } else {
          EXPECT_EQ(got, want) << "padding written at " << i << "," << j;
        }
        continue;
      }
      ASSERT_NEAR(got, want, tolerance * (1 + std::abs(want)))
          << "m=" << s.m << " n=" << s.n << " k=" << s.k << " ta=" << trans_a << " tb=" << trans_b
          << " alpha=" << alpha << " beta=" << beta << " at " << i << "," << j;
    }
  }
}

template <typename T>
void CheckAllPaths(T tolerance, bool bfloat16 = false) {
  // k = 1..4 take ThinGemm, 5, 9 and 130 the blocked GEMM; m = 300 crosses
  // ThinGemm's OpenMP threshold (m * n >= 65536) with n = 256.
  const Shape shapes[] = {{7, 5, 1}, {7, 5, 2},   {33, 17, 3},  {9, 128, 4}, {300, 256, 2},
                          {6, 4, 5}, {20, 32, 9}, {11, 7, 130}, {1, 1, 1}};
  const T alphas[] = {T(1), T(-0.5)};
  const T betas[] = {T(0), T(1), T(0.25)};
  for (const Shape& s : shapes) {
    if (bfloat16 && s.k <= 4) continue;  // thin products stay float32 (the float test)
    for (bool ta : {false, true})
      for (bool tb : {false, true})
        for (T alpha : alphas)
          for (T beta : betas) CheckAgainstLoop<T>(ta, tb, s, alpha, beta, tolerance, bfloat16);
  }
}

TEST(GemmTest, DoubleMatchesTripleLoopOnEveryPath) { CheckAllPaths<double>(1e-13); }

TEST(GemmTest, FloatMatchesTripleLoopOnEveryPath) { CheckAllPaths<float>(2e-5f); }

TEST(GemmTest, Bfloat16ProductsMatchTheLoopOnRoundedOperands) {
  if (!kernels::CpuHasBfloat16()) GTEST_SKIP() << "no native bf16: " << kernels::IsaDescription();
  ScopedGemmPrecision bf16(kernels::GemmPrecision::kBfloat16);
  // The products of rounded operands are exact in float32; only the float32
  // accumulation order differs from the long double loop.
  CheckAllPaths<float>(2e-5f, /*bfloat16=*/true);
}

TEST(GemmTest, Bfloat16RoundsToNearestEven) {
  if (!kernels::CpuHasBfloat16()) GTEST_SKIP() << "no native bf16: " << kernels::IsaDescription();
  ScopedGemmPrecision bf16(kernels::GemmPrecision::kBfloat16);
  // C (1 x 1) = a . b over k = 5 with b = e_0: C = bf16(a_0). 1 + 2^-8 is
  // halfway between 1 and 1 + 2^-7 (ties to the even 1); 1 + 3 * 2^-8 is
  // halfway between 1 + 2^-7 and 1 + 2^-6 (ties to the even 1 + 2^-6).
  const float tie_down = 1.0f + std::ldexp(1.0f, -8), tie_up = 1.0f + 3 * std::ldexp(1.0f, -8);
  const float just_above = 1.0f + std::ldexp(1.0f, -8) + std::ldexp(1.0f, -20);
  const float cases[][2] = {{tie_down, 1.0f},
                            {tie_up, 1.0f + std::ldexp(1.0f, -6)},
                            {just_above, 1.0f + std::ldexp(1.0f, -7)},
                            {-tie_up, -(1.0f + std::ldexp(1.0f, -6))},
                            {3.0f, 3.0f}};
  for (const auto& [x, want] : cases) {
    const std::vector<float> a = {x, 7.0f, 7.0f, 7.0f, 7.0f}, b = {1.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    float c = std::numeric_limits<float>::quiet_NaN();
    kernels::Gemm(false, false, 1, 1, 5, 1.0f, a.data(), 5, b.data(), 1, 0.0f, &c, 1);
    EXPECT_EQ(c, want) << "x = " << x;
    EXPECT_EQ(c, RoundedToBfloat16(x));
  }
}

TEST(GemmTest, OnlyBfloat16ProductsWithKAbove4Round) {
  EXPECT_FALSE(kernels::GemmRoundsToBfloat16(130));  // float32 precision
  if (!kernels::CpuHasBfloat16()) GTEST_SKIP() << "no native bf16: " << kernels::IsaDescription();
  ScopedGemmPrecision bf16(kernels::GemmPrecision::kBfloat16);
  EXPECT_FALSE(kernels::GemmRoundsToBfloat16(4));  // a thin float32 product
  EXPECT_TRUE(kernels::GemmRoundsToBfloat16(5));
}

TEST(GemmTest, RoundToBfloat16MatchesTheNearestEvenDefinition) {
  // A strided 3 x 5 source (leading dimension 7) into a dense 3 x 5 copy.
  std::vector<float> src(3 * 7);
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> uniform(-300, 300);
  for (float& v : src) v = uniform(rng);
  src[0] = 1.0f + std::ldexp(1.0f, -8);  // a tie: to the even 1
  std::vector<uint16_t> dst(3 * 5);
  kernels::RoundToBfloat16(3, 5, src.data(), 7, dst.data());
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 5; ++c) {
      const uint32_t bits = static_cast<uint32_t>(dst[r * 5 + c]) << 16;
      float value;
      std::memcpy(&value, &bits, sizeof(value));
      EXPECT_EQ(value, RoundedToBfloat16(src[r * 7 + c])) << r << "," << c;
    }
  }
  EXPECT_EQ(dst[0], 0x3f80);  // 1.0f
}

// Whole vectors of 16 and the columns past them, with the values whose
// bfloat16 bits are easy to get wrong: denormals (a hardware conversion
// treats them as zero), zeros of both signs, infinities, NaNs (quiet and
// signalling: they stay NaN, with the quiet bit set), ties, and the largest
// float (rounds to infinity). The expected bits come from the definition:
// 8 significant bits for normal values, the quantum 2^-133 of bfloat16's
// denormals below 2^-126, the upper half of a NaN with its quiet bit set.
uint16_t DefinitionBfloat16Bits(float x) {
  uint32_t u;
  std::memcpy(&u, &x, sizeof(u));
  if (std::isnan(x)) return static_cast<uint16_t>((u >> 16) | 0x40u);
  float rounded;
  if (std::isinf(x)) {
    rounded = x;
  } else if (std::abs(x) < std::ldexp(1.0f, -126)) {
    rounded = static_cast<float>(std::ldexp(std::nearbyint(std::ldexp(double(x), 133)), -133));
  } else {
    rounded = RoundedToBfloat16(x);
  }
  uint32_t r;
  std::memcpy(&r, &rounded, sizeof(r));
  if (rounded == 0.0f) r = u & 0x80000000u;  // a zero keeps the sign of x
  return static_cast<uint16_t>(r >> 16);
}

TEST(GemmTest, RoundRowsToBfloat16KeepsTheDefinitionOnSpecialValues) {
  const int64_t rows = 4, cols = 100;
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> uniform(-300, 300);
  std::vector<float> src(rows * cols);
  for (float& v : src) v = uniform(rng);
  auto from_bits = [](uint32_t bits) {
    float v;
    std::memcpy(&v, &bits, sizeof(v));
    return v;
  };
  const std::vector<float> special = {from_bits(0x00000001u),
                                      from_bits(0x807fffffu),
                                      from_bits(0x00008000u),
                                      from_bits(0x00018000u),
                                      from_bits(0x00400000u),
                                      0.0f,
                                      -0.0f,
                                      std::numeric_limits<float>::infinity(),
                                      -std::numeric_limits<float>::infinity(),
                                      std::numeric_limits<float>::quiet_NaN(),
                                      from_bits(0x7f800001u),
                                      from_bits(0xff812345u),
                                      1.0f + std::ldexp(1.0f, -8),
                                      1.0f + 3 * std::ldexp(1.0f, -8),
                                      std::numeric_limits<float>::max(),
                                      std::numeric_limits<float>::min()};
  // Row 0: special values in its first vector and past the last whole one;
  // row 1: one denormal in a vector of ordinary values; rows 2-3 ordinary.
  for (size_t i = 0; i < special.size(); ++i) src[i] = special[i];
  for (size_t i = 0; i < 4; ++i) src[96 + i] = special[i * 3];
  src[cols + 37] = from_bits(0x00000101u);
  std::vector<uint16_t> dst(rows * cols);
  kernels::RoundRowsToBfloat16(rows, cols, src.data(), cols, dst.data(), cols);
  for (int64_t i = 0; i < rows * cols; ++i)
    EXPECT_EQ(dst[i], DefinitionBfloat16Bits(src[i])) << "value " << i << " = " << src[i];
  EXPECT_EQ(dst[0], 0x0000);   // 2^-149 rounds to +0
  EXPECT_EQ(dst[3], 0x0002);   // 0x00018000 = 1.5 quanta of 2^-133: the tie goes to even 2
  EXPECT_EQ(dst[14], 0x7f80);  // the largest float rounds to infinity
}

// LinearBiasRelu against its definition, Gemm then AddRowVectorRelu, bit
// for bit: thin products (k <= 4, one pass) and a blocked one (k = 6), rows
// enough for the threaded loop, values around zero so that the ReLU cuts.
TEST(GemmTest, LinearBiasReluIsGemmThenAddRowVectorRelu) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> uniform(-2, 2);
  for (int64_t k : {1, 2, 3, 4, 6}) {
    for (int64_t rows : {5, 700}) {
      const int64_t out = 128;
      std::vector<float> x(rows * k), w(out * k), bias(out);
      for (float& v : x) v = uniform(rng);
      for (float& v : w) v = uniform(rng);
      for (float& v : bias) v = uniform(rng);
      std::vector<float> got(rows * out, std::numeric_limits<float>::quiet_NaN()), want(rows * out);
      kernels::LinearBiasRelu(rows, out, k, x.data(), w.data(), bias.data(), got.data());
      kernels::Gemm(false, true, rows, out, k, 1.0f, x.data(), k, w.data(), k, 0.0f, want.data(),
                    out);
      kernels::AddRowVectorRelu(rows, out, want.data(), bias.data(), want.data());
      EXPECT_EQ(std::memcmp(got.data(), want.data(), sizeof(float) * got.size()), 0)
          << "k " << k << " rows " << rows;
      int64_t zeros = 0;
      for (float v : got) zeros += v == 0.0f;
      EXPECT_GT(zeros, 0) << "the ReLU never cut";
      EXPECT_LT(zeros, rows * out) << "the ReLU cut everything";
    }
  }
}

// Gemm under bf16 precision against GemmBfloat16 on the same operands given
// rounded once (both, or one of them): the same bits, for every transpose,
// strides, alpha and beta.
TEST(GemmTest, OperandsRoundedOnceGiveGemmsBits) {
  if (!kernels::CpuHasBfloat16()) GTEST_SKIP() << "no native bf16: " << kernels::IsaDescription();
  ScopedGemmPrecision bf16(kernels::GemmPrecision::kBfloat16);
  const Shape shapes[] = {{6, 4, 5}, {37, 128, 130}, {512, 128, 1536}};
  std::mt19937 rng(21);
  std::uniform_real_distribution<float> uniform(-1, 1);
  for (const Shape& s : shapes) {
    for (bool ta : {false, true}) {
      for (bool tb : {false, true}) {
        for (float beta : {0.0f, 0.5f}) {
          const int64_t a_rows = ta ? s.k : s.m, a_cols = ta ? s.m : s.k;
          const int64_t b_rows = tb ? s.n : s.k, b_cols = tb ? s.k : s.n;
          const int64_t lda = a_cols + 3, ldb = b_cols + 1;
          std::vector<float> a(a_rows * lda), b(b_rows * ldb), c0(s.m * s.n);
          for (float& v : a) v = uniform(rng);
          for (float& v : b) v = uniform(rng);
          for (float& v : c0) v = uniform(rng);
          std::vector<uint16_t> a16(a_rows * a_cols), b16(b_rows * b_cols);
          kernels::RoundToBfloat16(a_rows, a_cols, a.data(), lda, a16.data());
          kernels::RoundToBfloat16(b_rows, b_cols, b.data(), ldb, b16.data());
          std::vector<float> want = c0;
          kernels::Gemm(ta, tb, s.m, s.n, s.k, -0.5f, a.data(), lda, b.data(), ldb, beta,
                        want.data(), s.n);
          const kernels::Bfloat16Operand a_given[] = {{nullptr, a16.data(), a_cols},
                                                      {a.data(), nullptr, lda},
                                                      {nullptr, a16.data(), a_cols}};
          const kernels::Bfloat16Operand b_given[] = {{nullptr, b16.data(), b_cols},
                                                      {nullptr, b16.data(), b_cols},
                                                      {b.data(), nullptr, ldb}};
          for (int i = 0; i < 3; ++i) {
            std::vector<float> got = c0;
            kernels::GemmBfloat16(ta, tb, s.m, s.n, s.k, -0.5f, a_given[i], b_given[i], beta,
                                  got.data(), s.n);
            ASSERT_EQ(std::memcmp(got.data(), want.data(), sizeof(float) * got.size()), 0)
                << "m=" << s.m << " n=" << s.n << " k=" << s.k << " ta=" << ta << " tb=" << tb
                << " beta=" << beta << " operands given " << i;
          }
        }
      }
    }
  }
}

TEST(GemmTest, OneDnnProductsGiveTheSameBitsOnEveryRun) {
  // Fixed shape and thread count: oneDNN's blocking and summation order are
  // fixed too, so the same inputs give the same bits (determinism of
  // training with a seed).
  const int64_t m = 700, n = 128, k = 300;
  std::vector<float> a(m * k), b(n * k), c1(m * n), c2(m * n);
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> uniform(-1, 1);
  for (float& v : a) v = uniform(rng);
  for (float& v : b) v = uniform(rng);
  const int threads = kernels::NumThreads();
  kernels::SetNumThreads(2);
  kernels::Gemm(false, true, m, n, k, 1.0f, a.data(), k, b.data(), k, 0.0f, c1.data(), n);
  kernels::Gemm(false, true, m, n, k, 1.0f, a.data(), k, b.data(), k, 0.0f, c2.data(), n);
  kernels::SetNumThreads(threads);
  EXPECT_EQ(c1, c2);
}

TEST(GemmTest, ThinProductsUseTheirThreadsOutsideAParallelRegion) {
  // The same thin product with 1 and 2 kernel threads gives the same bits:
  // each row is the same sum whichever thread writes it.
  const int64_t m = 4000, n = 128, k = 2;
  std::vector<float> a(m * k), b(n * k), c1(m * n), c2(m * n);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uniform(-1, 1);
  for (float& v : a) v = uniform(rng);
  for (float& v : b) v = uniform(rng);
  const int threads = kernels::NumThreads();
  kernels::SetNumThreads(1);
  kernels::Gemm(false, true, m, n, k, 1.0f, a.data(), k, b.data(), k, 0.0f, c1.data(), n);
  kernels::SetNumThreads(2);
  kernels::Gemm(false, true, m, n, k, 1.0f, a.data(), k, b.data(), k, 0.0f, c2.data(), n);
  kernels::SetNumThreads(threads);
  EXPECT_EQ(c1, c2);
  EXPECT_FLOAT_EQ(c1[0], a[0] * b[0] + a[1] * b[1]);
}

// A bf16 product whose operand lies inside a held array reads the copy
// rounded when it was held (the same bits as rounding per product), until
// its last holder releases it; a product that reaches past the array's end
// rounds its operand itself.
TEST(GemmTest, HeldBfloat16CopiesStandForTheirValuesUntilReleased) {
  if (!kernels::CpuHasBfloat16()) GTEST_SKIP() << "no native bf16: " << kernels::IsaDescription();
  ScopedGemmPrecision bf16(kernels::GemmPrecision::kBfloat16);
  const int64_t m = 40, n = 24, k = 32, ldw = 50, first_col = 10;  // w: n rows of ldw values
  const std::vector<float> x = testing::RandomFloats(m * k, 21);
  std::vector<float> weights = testing::RandomFloats(n * ldw, 22);
  const std::vector<float> original = weights;
  // y = x w^T on columns [first_col, first_col + k) of the weights.
  auto product = [&](const std::vector<float>& w) {
    std::vector<float> y(m * n);
    kernels::Gemm(false, true, m, n, k, 1.0f, x.data(), k, w.data() + first_col, ldw, 0.0f,
                  y.data(), n);
    return y;
  };
  const std::vector<float> want = product(original);
  for (float& v : weights) v *= 3.0f;
  const std::vector<float> tripled = product(weights);
  weights = original;

  kernels::HoldBfloat16Copy(weights.data(), n * ldw);
  kernels::HoldBfloat16Copy(weights.data(), n * ldw);  // a second holder
  EXPECT_TRUE(testing::SameBits(product(weights), want));
  EXPECT_NE(kernels::HeldBfloat16Copy(weights.data() + first_col, n, k, ldw), nullptr);
  // Past the array's end: not held.
  EXPECT_EQ(kernels::HeldBfloat16Copy(weights.data() + first_col, n + 1, k, ldw), nullptr);
  for (float& v : weights) v *= 3.0f;  // breaks the contract, to see the copy being read
  EXPECT_TRUE(testing::SameBits(product(weights), want));
  kernels::ReleaseBfloat16Copy(weights.data(), n * ldw);
  EXPECT_TRUE(testing::SameBits(product(weights), want)) << "released by one of two holders";
  kernels::ReleaseBfloat16Copy(weights.data(), n * ldw);
  EXPECT_EQ(kernels::HeldBfloat16Copy(weights.data() + first_col, n, k, ldw), nullptr);
  EXPECT_TRUE(testing::SameBits(product(weights), tripled));
}

}  // namespace
}  // namespace ssli::nets
