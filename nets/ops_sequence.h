// Ops on sequences in the time-major layout used by ActorNet (SPEC §5).
//
// A batch of N sequences of L steps with C channels, PyTorch's (N, C, L)
// Conv1d tensor, is stored as an (N*L, C) matrix: row n*L + l holds step l of
// sequence n. A Conv1d is then Im2Col1d followed by one Linear over all
// sequences at once, with the PyTorch weight (C_out, C_in, K) read as a
// C_out x (C_in*K) matrix; GroupNorm over C x L uses rows_per_sample = L.
//
//   Var<float> cols = Im2Col1d(x, /*steps=*/20, /*kernel=*/3, /*stride=*/2, /*padding=*/1);
//   Var<float> y = Linear(cols, conv_weight);        // (N*10, C_out)
//   Var<float> up = Upsample2x(y, /*steps=*/10);     // (N*20, C_out)
#pragma once

#include "nets/tape.h"

namespace ssli::nets {

// Output steps of a Conv1d: (steps + 2*padding - kernel) / stride + 1.
int ConvOutputSteps(int steps, int kernel, int stride, int padding);

// x (N*steps, C) -> (N*L_out, C*kernel), column c*kernel + k of output row
// (n, l) = x[n*steps + l*stride + k - padding, c], zero outside [0, steps).
template <typename T>
Var<T> Im2Col1d(const Var<T>& x, int steps, int kernel, int stride, int padding);

// Linear interpolation to twice the steps, PyTorch's
// F.interpolate(scale_factor=2, mode="linear", align_corners=False):
// out[2i] = 0.25 x[max(i-1, 0)] + 0.75 x[i], out[2i+1] = 0.75 x[i] + 0.25 x[min(i+1, L-1)].
// x (N*steps, C) -> (N*2*steps, C).
template <typename T>
Var<T> Upsample2x(const Var<T>& x, int steps);

}  // namespace ssli::nets
