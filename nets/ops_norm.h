// GroupNorm on the tape, fused with the residual add and ReLU that follow it
// in LaneGCN's layers (SPEC §5: GroupNorm with one group = LayerNorm over the
// channels of a row, or over C x L of a sample in the time-major layout).
//
//   y = act(gamma * (x - mean) / sqrt(var + eps) + beta + residual)
//
// statistics per (sample, group): a sample is `rows_per_sample` consecutive
// rows, split into `groups` column groups; var is biased (PyTorch).
//
//   Var<float> h = GroupNorm(Linear(x, w), gamma, beta, {.relu = true});
//   Var<float> out = GroupNorm(Linear(h, w2), g2, b2, {.relu = true}, x);  // Res block
//   Var<float> c = GroupNorm(conv, g, b, {.rows_per_sample = 20});         // (N*20, C)
#pragma once

#include "nets/tape.h"

namespace ssli::nets {

struct GroupNormOptions {
  int rows_per_sample = 1;  // L for the (N*L, C) layout of an (N, C, L) tensor
  int groups = 1;           // column groups per row (needs rows_per_sample == 1 if > 1)
  bool relu = false;        // apply ReLU last
  double eps = 1e-5;        // PyTorch's default
};

// gamma and beta are 1 x cols; residual is invalid (none) or shaped as x.
template <typename T>
Var<T> GroupNorm(const Var<T>& x, const Var<T>& gamma, const Var<T>& beta,
                 const GroupNormOptions& options = {}, const Var<T>& residual = Var<T>());

}  // namespace ssli::nets
