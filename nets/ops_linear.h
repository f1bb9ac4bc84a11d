// Matrix products on the tape (tape.h): general MatMul, the Linear layer
// y = x W^T + b of PyTorch's nn.Linear (W stored out x in, row-major), and a
// grouped Linear that applies G different weight matrices to G column
// groups at once (the K = 6 header modes, SPEC §5).
//
//   Var<float> y = Linear(x, w, b);              // x (R x in), w (out x in), b (1 x out)
//   Var<float> q = Linear(x, w_cat, {}, 128);    // uses columns 128.. of a wider weight
//   Var<float> z = GroupedLinear(h, w6, b6, 6);  // h (R x 6*in), w6 (6*out x in)
#pragma once

#include "nets/tape.h"

namespace ssli::nets {

// op(a) * op(b), op = transpose when the flag is set.
template <typename T>
Var<T> MatMul(const Var<T>& a, const Var<T>& b, bool transpose_a = false, bool transpose_b = false);

// x W[:, c0 : c0 + in]^T + bias, c0 = first_weight_col, in = x.cols(); x is
// R x in, W is out x (>= c0 + in), bias is 1 x out or invalid (none). The
// column window lets one stored weight serve a concatenated input piece by
// piece: Linear(cat(a, b), W) == Linear(a, W) + Linear(b, W, {}, a.cols()).
template <typename T>
Var<T> Linear(const Var<T>& x, const Var<T>& weight, const Var<T>& bias = Var<T>(),
              int first_weight_col = 0);

// Column group g of the result (out columns) = column group g of x (in
// columns) times W_g^T + bias_g, where W_g = rows [g*out, (g+1)*out) of
// weight (G*out x in) and bias (1 x G*out, or invalid) holds all groups.
template <typename T>
Var<T> GroupedLinear(const Var<T>& x, const Var<T>& weight, const Var<T>& bias, int groups);

}  // namespace ssli::nets
