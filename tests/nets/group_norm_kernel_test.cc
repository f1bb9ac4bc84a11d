// kernels::GroupNormForward in float against a scalar model of the summation
// order it keeps (nets/kernels/group_norm.cc): per row, one partial sum per
// vector lane (16 lanes with the x86-64-v4 kernels, 8 with x86-64-v3), the
// columns past the last whole vector added to lane 0, the lanes added to the
// block's total in lane order; squared deviations with fused multiply-adds.
// Bit for bit, so that a faster kernel cannot move a bit of any output.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nets/kernels/kernels.h"

namespace ssli::nets {
namespace {

int64_t KernelLanes() {
  return std::string(kernels::IsaDescription()).find("x86-64-v4") != std::string::npos ? 16 : 8;
}

// total += the row's sum (or the sum of its squared deviations from mean).
void AddRowSum(int64_t lanes, int64_t cols, const float* x, bool squares, float mean,
               float* total) {
  std::vector<float> lane(lanes, 0.0f);
  int64_t c = 0;
  auto add = [&](int64_t l, float v) {
    if (squares) {
      const float d = v - mean;
      lane[l] = std::fma(d, d, lane[l]);
    } else {
      lane[l] += v;
    }
  };
  for (; c + lanes <= cols; c += lanes)
    for (int64_t l = 0; l < lanes; ++l) add(l, x[c + l]);
  for (; c < cols; ++c) add(0, x[c]);
  for (int64_t l = 0; l < lanes; ++l) *total += lane[l];
}

struct Output {
  std::vector<float> xhat, inv_std, y;
};

Output ReferenceForward(const kernels::GroupNormShape& s, const std::vector<float>& x,
                        const std::vector<float>& gamma, const std::vector<float>& beta,
                        const std::vector<float>* residual, bool relu, float eps) {
  const int64_t lanes = KernelLanes();
  const int64_t block_cols = s.cols / s.groups;
  const int64_t blocks = s.rows / s.rows_per_sample * s.groups;
  const int64_t n = s.rows_per_sample * block_cols;
  Output out{std::vector<float>(x.size()), std::vector<float>(blocks),
             std::vector<float>(x.size())};
  for (int64_t b = 0; b < blocks; ++b) {
    const int64_t c0 = (b % s.groups) * block_cols;
    const int64_t base = (b / s.groups) * s.rows_per_sample * s.cols + c0;
    float sum = 0.0f;
    for (int64_t r = 0; r < s.rows_per_sample; ++r)
      AddRowSum(lanes, block_cols, &x[base + r * s.cols], false, 0.0f, &sum);
    const float mean = sum / static_cast<float>(n);
    float sq = 0.0f;
    for (int64_t r = 0; r < s.rows_per_sample; ++r)
      AddRowSum(lanes, block_cols, &x[base + r * s.cols], true, mean, &sq);
    const float inv = 1.0f / std::sqrt(sq / static_cast<float>(n) + eps);
    out.inv_std[b] = inv;
    for (int64_t r = 0; r < s.rows_per_sample; ++r) {
      for (int64_t c = 0; c < block_cols; ++c) {
        const int64_t i = base + r * s.cols + c;
        const float h = (x[i] - mean) * inv;
        out.xhat[i] = h;
        float v = std::fma(gamma[c0 + c], h, beta[c0 + c]);
        if (residual) v += (*residual)[i];
        if (relu) v = v <= 0.0f ? 0.0f : v;
        out.y[i] = v;
      }
    }
  }
  return out;
}

bool SameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

std::vector<float> Random(int64_t n, std::mt19937* rng) {
  // Offset values, so that a different summation order would round differently.
  std::uniform_real_distribution<float> uniform(-3.0f, 5.0f);
  std::vector<float> v(n);
  for (float& e : v) e = uniform(*rng);
  return v;
}

TEST(GroupNormKernelTest, ForwardKeepsTheLaneSummationOrderBitForBit) {
  std::mt19937 rng(11);
  // {rows, cols, rows_per_sample, groups}: 128-wide rows in a count that
  // leaves a partial batch of blocks, Conv1d samples of several rows, column
  // groups, and rows with columns past the last whole vector (or fewer
  // columns than one vector).
  const std::vector<kernels::GroupNormShape> shapes = {{37, 128, 1, 1}, {60, 32, 6, 1},
                                                       {40, 64, 1, 4},  {90, 20, 3, 1},
                                                       {19, 7, 1, 1},   {16, 96, 1, 3}};
  for (const kernels::GroupNormShape& shape : shapes) {
    const int64_t n = shape.rows * shape.cols;
    const std::vector<float> x = Random(n, &rng), gamma = Random(shape.cols, &rng),
                             beta = Random(shape.cols, &rng), residual = Random(n, &rng);
    for (bool with_residual : {false, true}) {
      for (bool relu : {false, true}) {
        const Output want = ReferenceForward(shape, x, gamma, beta,
                                             with_residual ? &residual : nullptr, relu, 1e-5f);
        Output got{std::vector<float>(n), std::vector<float>(want.inv_std.size()),
                   std::vector<float>(n)};
        kernels::GroupNormForward(shape, x.data(), gamma.data(), beta.data(),
                                  with_residual ? residual.data() : nullptr, relu, 1e-5f,
                                  got.xhat.data(), got.inv_std.data(), got.y.data());
        const std::string where = std::to_string(shape.rows) + "x" + std::to_string(shape.cols) +
                                  " per sample " + std::to_string(shape.rows_per_sample) +
                                  " groups " + std::to_string(shape.groups) + " residual " +
                                  std::to_string(with_residual) + " relu " + std::to_string(relu);
        EXPECT_TRUE(SameBits(got.inv_std, want.inv_std)) << where;
        EXPECT_TRUE(SameBits(got.xhat, want.xhat)) << where;
        EXPECT_TRUE(SameBits(got.y, want.y)) << where;
      }
    }
  }
}

// GroupNormBackward on blocks of one row runs 8 blocks at a time where the
// columns fill whole vectors (group_norm.cc, OneRowBlocks). A block's dx and
// residual adjoint must not depend on the blocks it is grouped with: the same
// bits as the kernel called on its row alone, and within float rounding of a
// double-precision reference; dgamma / dbeta the model of their order (per
// thread, rows in order, dz * xhat fused, then the threads' partials added to
// the accumulated values in thread order). That the lane order is the one
// GCC gave the one-block loop is checked on the SUMO batch's gradient hash
// (docs/kernels.md, "GroupNorm backward").
TEST(GroupNormKernelTest, BackwardOfOneRowBlocksDoesNotDependOnItsGroup) {
  std::mt19937 rng(12);
  // {rows, cols, rows_per_sample, groups}: 8-block groups and a remainder,
  // column groups, enough rows for two threads.
  const std::vector<kernels::GroupNormShape> shapes = {
      {43, 128, 1, 1}, {21, 48, 1, 1}, {40, 64, 1, 4}, {325, 128, 1, 1}};
  for (const kernels::GroupNormShape& shape : shapes) {
    const int64_t n = shape.rows * shape.cols, c = shape.cols;
    const std::vector<float> dy = Random(n, &rng), y = Random(n, &rng), xhat = Random(n, &rng),
                             inv = Random(shape.rows * shape.groups, &rng), gamma = Random(c, &rng),
                             dx0 = Random(n, &rng), dres0 = Random(n, &rng),
                             dgamma0 = Random(c, &rng), dbeta0 = Random(c, &rng);
    const int threads = shape.rows > 300 ? 2 : 1;
    for (bool relu : {false, true}) {
      for (int mode = 0; mode < 3; ++mode) {  // accumulate nothing / dx and dres / no dres
        const bool acc = mode == 1, with_res = mode != 2;
        kernels::SetNumThreads(threads);
        std::vector<float> dx = dx0, dres = dres0, dgamma = dgamma0, dbeta = dbeta0;
        kernels::GroupNormBackward(
            shape, dy.data(), y.data(), xhat.data(), inv.data(), gamma.data(), relu, dx.data(), acc,
            with_res ? dres.data() : nullptr, acc, dgamma.data(), dbeta.data());
        kernels::SetNumThreads(1);
        std::vector<float> want_dx = dx0, want_dres = dres0, ignored_g(c), ignored_b(c);
        kernels::GroupNormShape row = shape;
        row.rows = 1;
        for (int64_t r = 0; r < shape.rows; ++r) {
          kernels::GroupNormBackward(row, dy.data() + r * c, y.data() + r * c, xhat.data() + r * c,
                                     inv.data() + r * shape.groups, gamma.data(), relu,
                                     want_dx.data() + r * c, acc,
                                     with_res ? want_dres.data() + r * c : nullptr, acc,
                                     ignored_g.data(), ignored_b.data());
        }
        std::vector<float> want_dgamma = dgamma0, want_dbeta = dbeta0;
        for (int t = 0; t < threads; ++t) {
          const int64_t q = shape.rows / threads, extra = shape.rows % threads;
          const int64_t begin = t * q + std::min<int64_t>(t, extra);
          const int64_t end = begin + q + (t < extra ? 1 : 0);
          std::vector<float> pg(c, 0.0f), pb(c, 0.0f);
          for (int64_t r = begin; r < end; ++r) {
            for (int64_t k = 0; k < c; ++k) {
              const float dz = !relu || y[r * c + k] > 0.0f ? dy[r * c + k] : 0.0f;
              pg[k] = std::fma(dz, xhat[r * c + k], pg[k]);
              pb[k] += dz;
            }
          }
          for (int64_t k = 0; k < c; ++k) want_dgamma[k] += pg[k], want_dbeta[k] += pb[k];
        }
        const std::string where = std::to_string(shape.rows) + "x" + std::to_string(c) +
                                  " groups " + std::to_string(shape.groups) + " relu " +
                                  std::to_string(relu) + " mode " + std::to_string(mode);
        EXPECT_TRUE(SameBits(dx, want_dx)) << where;
        // One group per block here (block_cols = cols / groups values).
        const int64_t bc = c / shape.groups;
        double worst = 0;
        for (int64_t blk = 0; blk < shape.rows * shape.groups; ++blk) {
          const int64_t o = blk / shape.groups * c + blk % shape.groups * bc;
          double sum_d = 0, sum_dh = 0;
          std::vector<double> dzg(bc);
          for (int64_t k = 0; k < bc; ++k) {
            const double dz = !relu || y[o + k] > 0.0f ? dy[o + k] : 0.0;
            dzg[k] = dz * gamma[blk % shape.groups * bc + k];
            sum_d += dzg[k];
            sum_dh += dzg[k] * xhat[o + k];
          }
          const double iv = inv[blk];
          for (int64_t k = 0; k < bc; ++k) {
            const double ref = (acc ? dx0[o + k] : 0.0) + iv * dzg[k] - iv * sum_d / bc -
                               xhat[o + k] * iv * sum_dh / bc;
            worst = std::max(worst, std::abs(dx[o + k] - ref) / (1.0 + std::abs(ref)));
          }
        }
        EXPECT_LT(worst, 1e-4) << where;
        EXPECT_TRUE(SameBits(dres, want_dres)) << where;
        EXPECT_TRUE(SameBits(dgamma, want_dgamma)) << where;
        EXPECT_TRUE(SameBits(dbeta, want_dbeta)) << where;
      }
    }
  }
}

}  // namespace
}  // namespace ssli::nets
