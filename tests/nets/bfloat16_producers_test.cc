// The producers that write a product's bfloat16 operand directly
// (kernels.h: RoundRowsToBfloat16, SegmentSumRowsToBfloat16,
// Im2Col1dToBfloat16) give, bit for bit, their float kernel followed by
// RoundToBfloat16; the one-pass AddRowVectorRelu and a GroupNormForward
// that stores no xhat give the bits of the passes they replace. (The bf16
// GraphConv that gathers its chunks with them: ops_graph_test.cc.)
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nets/kernels/kernels.h"
#include "tests/nets/bfloat16_testing.h"

namespace ssli::nets {
namespace {

using testing::SameBits;

// Values of many magnitudes and signs, with a NaN, infinities, a zero of
// each sign and a bfloat16 tie (0x3f808000 lies halfway between two
// bfloat16 values) every few entries.
std::vector<float> Values(int64_t size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> mantissa(-1, 1);
  std::uniform_int_distribution<int> exponent(-20, 20);
  std::vector<float> v(size);
  for (float& x : v) x = std::ldexp(mantissa(rng), exponent(rng));
  uint32_t tie = 0x3f808000u;
  float tie_value;
  std::memcpy(&tie_value, &tie, sizeof tie_value);
  const float special[] = {std::numeric_limits<float>::quiet_NaN(),
                           std::numeric_limits<float>::infinity(),
                           -std::numeric_limits<float>::infinity(),
                           0.0f,
                           -0.0f,
                           tie_value};
  for (int64_t i = 0; i < size; i += 37) v[i] = special[(i / 37) % 6];
  return v;
}

TEST(Bfloat16ProducersTest, RoundRowsToBfloat16IsRoundToBfloat16WithStrides) {
  const int64_t rows = 9, cols = 35, lds = 40, ldd = 50;
  const std::vector<float> src = Values(rows * lds, 1);
  std::vector<uint16_t> got(rows * ldd, 0xabcd), want(rows * cols);
  kernels::RoundRowsToBfloat16(rows, cols, src.data(), lds, got.data(), ldd);
  kernels::RoundToBfloat16(rows, cols, src.data(), lds, want.data());
  for (int64_t r = 0; r < rows; ++r) {
    EXPECT_EQ(std::memcmp(got.data() + r * ldd, want.data() + r * cols, 2 * cols), 0) << r;
    EXPECT_EQ(got[r * ldd + cols], 0xabcd) << "wrote past row " << r;
  }
}

TEST(Bfloat16ProducersTest, SegmentSumRowsToBfloat16RoundsSegmentSumRows) {
  // Rows with no term, one term (rounded as is) and up to five, repeated
  // sources; 130 columns (not a multiple of the vector width).
  const int64_t src_rows = 30, cols = 130, rows = 200, ld = 2 * cols;
  const std::vector<float> src = Values(src_rows * cols, 2);
  std::mt19937 rng(3);
  std::vector<int32_t> offsets = {0}, index;
  for (int64_t r = 0; r < rows; ++r) {
    const int terms = static_cast<int>(rng() % 6);
    for (int t = 0; t < terms; ++t) index.push_back(static_cast<int32_t>(rng() % src_rows));
    offsets.push_back(static_cast<int32_t>(index.size()));
  }
  // Into the right half of rows `ld` wide, as GraphConv's chunks are.
  std::vector<uint16_t> got(rows * ld, 0xabcd), want(rows * cols);
  kernels::SegmentSumRowsToBfloat16(rows, cols, src.data(), cols, offsets.data(), index.data(),
                                    got.data() + cols, ld);
  std::vector<float> sums(rows * cols);
  kernels::SegmentSumRows(rows, cols, src.data(), cols, offsets.data(), index.data(), sums.data(),
                          cols, false);
  kernels::RoundToBfloat16(rows, cols, sums.data(), cols, want.data());
  for (int64_t r = 0; r < rows; ++r) {
    EXPECT_EQ(std::memcmp(got.data() + r * ld + cols, want.data() + r * cols, 2 * cols), 0) << r;
    EXPECT_EQ(got[r * ld], 0xabcd) << "wrote into the left half of row " << r;
  }
}

TEST(Bfloat16ProducersTest, Im2Col1dToBfloat16RoundsIm2Col1d) {
  // Kernel 3 (ActorNet's Conv1d, its own interleaving path) and other
  // kernel widths, with and without padding; 200 sequences give enough work
  // for the threaded loop.
  for (int64_t n : {3, 200}) {
    for (int64_t kernel : {1, 2, 3, 5}) {
      for (int64_t padding : {int64_t{0}, kernel / 2}) {
        for (int64_t stride : {1, 2}) {
          const int64_t steps = 11, c = 7;
          const int64_t out_steps = (steps + 2 * padding - kernel) / stride + 1;
          const int64_t size = n * out_steps * c * kernel;
          const std::vector<float> x = Values(n * steps * c, 4);
          std::vector<float> columns(size);
          std::vector<uint16_t> got(size, 0xabcd), want(size);
          kernels::Im2Col1dToBfloat16(n, steps, c, kernel, stride, padding, out_steps, x.data(),
                                      got.data());
          kernels::Im2Col1d(n, steps, c, kernel, stride, padding, out_steps, x.data(),
                            columns.data());
          kernels::RoundToBfloat16(n * out_steps, c * kernel, columns.data(), c * kernel,
                                   want.data());
          EXPECT_TRUE(SameBits(got, want)) << "n " << n << " kernel " << kernel << " padding "
                                           << padding << " stride " << stride;
        }
      }
    }
  }
}

TEST(Bfloat16ProducersTest, AddRowVectorReluIsAddRowVectorThenRelu) {
  const int64_t rows = 50, cols = 33;
  const std::vector<float> x = Values(rows * cols, 5), b = Values(cols, 6);
  std::vector<float> got(rows * cols), want(rows * cols);
  kernels::AddRowVectorRelu(rows, cols, x.data(), b.data(), got.data());
  kernels::AddRowVector(rows, cols, x.data(), b.data(), want.data());
  kernels::Relu(rows * cols, want.data(), want.data());
  EXPECT_TRUE(SameBits(got, want));
  std::vector<float> in_place = x;  // y may alias x
  kernels::AddRowVectorRelu(rows, cols, in_place.data(), b.data(), in_place.data());
  EXPECT_TRUE(SameBits(in_place, want));
}

TEST(Bfloat16ProducersTest, GroupNormForwardWithoutXhatGivesTheSameOutput) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> uniform(-2, 2);
  auto random = [&](int64_t size) {
    std::vector<float> v(size);
    for (float& e : v) e = uniform(rng);
    return v;
  };
  // (N*L, C) samples of 6 rows, and rows in 4 column groups.
  for (const kernels::GroupNormShape shape :
       {kernels::GroupNormShape{60, 32, 6, 1}, kernels::GroupNormShape{40, 64, 1, 4}}) {
    const int64_t n = shape.rows * shape.cols;
    const int64_t blocks = shape.rows / shape.rows_per_sample * shape.groups;
    const std::vector<float> x = random(n), gamma = random(shape.cols), beta = random(shape.cols),
                             residual = random(n);
    for (bool relu : {false, true}) {
      std::vector<float> xhat(n), inv(blocks), inv_none(blocks), y(n), y_none(n);
      kernels::GroupNormForward(shape, x.data(), gamma.data(), beta.data(), residual.data(), relu,
                                1e-5f, xhat.data(), inv.data(), y.data());
      kernels::GroupNormForward(shape, x.data(), gamma.data(), beta.data(), residual.data(), relu,
                                1e-5f, nullptr, inv_none.data(), y_none.data());
      EXPECT_TRUE(SameBits(y, y_none)) << shape.rows_per_sample << " relu " << relu;
      EXPECT_TRUE(SameBits(inv, inv_none));
    }
  }
}

}  // namespace
}  // namespace ssli::nets
