// Products whose inner dimension k is tiny (the input MLPs on 2-D lane
// centres and segment vectors, the attention edge MLPs on 2-D offsets, the
// first 3-channel Conv1d), internal to the kernels library (gemm.cc).
//
// A BLAS handles them badly: OpenBLAS first zeroes C in a pass of its own
// (beta = 0), then packs both operands, then runs a kernel built for large k
// -- about 1 GFLOP/s on m x 128 x 2 products, 11 % of an inference step on
// SUMO scenes (measured with per-shape timing of nets_train_bench). Here
// each output row is written once, as a combination of the k rows of op(B):
//
//   c_i = beta * c_i + sum_p (alpha * op(A)_ip) * op(B)_p
//
// with op(B) copied once into a contiguous k x n block (a few KiB).
#pragma once

#include <cstdint>

namespace ssli::nets::kernels {

// The largest k that ThinGemm takes; beyond it a blocked GEMM is faster.
inline constexpr int64_t kThinGemmMaxK = 4;

// ThinGemm(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc) of
// isa_kernels.h: C = alpha * op(A) * op(B) + beta * C, row-major, for
// 1 <= k <= kThinGemmMaxK (the contract of kernels.h's Gemm: beta == 0 never
// reads C). Reached through ThinGemm of isa_dispatch.h.

}  // namespace ssli::nets::kernels
