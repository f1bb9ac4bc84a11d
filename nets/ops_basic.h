// Element-wise and reduction ops on the tape (tape.h).
//
// Shapes are checked before anything is recorded; a mismatch is a
// programmer bug (CHECK). Results require a gradient iff an input does.
//
//   Var<float> y = Relu(AddRowVector(MatMul(x, w, false, true), b));
//   Var<float> loss = Sum(Mul(y, mask));
#pragma once

#include <type_traits>

#include "nets/tape.h"

namespace ssli::nets {

// a + b, a - b, a * b (element-wise; same shapes).
template <typename T>
Var<T> Add(const Var<T>& a, const Var<T>& b);
template <typename T>
Var<T> Sub(const Var<T>& a, const Var<T>& b);
template <typename T>
Var<T> Mul(const Var<T>& a, const Var<T>& b);
// scale * x and x + offset.
template <typename T>
Var<T> Scale(const Var<T>& x, std::type_identity_t<T> scale);
template <typename T>
Var<T> AddScalar(const Var<T>& x, std::type_identity_t<T> offset);
// x (R x C) + b broadcast over rows; b is 1 x C.
template <typename T>
Var<T> AddRowVector(const Var<T>& x, const Var<T>& b);
// max(x, 0); the derivative at 0 is taken as 0 (as PyTorch).
template <typename T>
Var<T> Relu(const Var<T>& x);
// The same values as a constant: no adjoint flows back through it.
template <typename T>
Var<T> StopGradient(const Var<T>& x);
// Sum of all values (1 x 1), and sum over each row (R x 1).
template <typename T>
Var<T> Sum(const Var<T>& x);
template <typename T>
Var<T> RowSums(const Var<T>& x);

}  // namespace ssli::nets
