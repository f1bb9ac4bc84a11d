// Ops the losses need (SPEC §6): row norms, softmax / log-softmax, Smooth-L1,
// element picks and the max-margin hinge.
//
//   Var<float> err = RowNorms(Sub(endpoints, gt));               // (R x 1)
//   Var<float> reg = Sum(Mul(SmoothL1(pred, gt, 1.0f), valid));  // masked Smooth-L1
//   Var<float> ce = Scale(Sum(PickElements(LogSoftmax(logits), rows, labels)), -1.0f / n);
//   Var<float> mm = Sum(MaxMargin(PickElements(cls, rows, best), PickElements(cls, rows, other),
//   0.2f));
#pragma once

#include <cstdint>
#include <span>
#include <type_traits>

#include "nets/tape.h"

namespace ssli::nets {

// (R x 1) Euclidean norm of each row; its derivative at a zero row is 0.
template <typename T>
Var<T> RowNorms(const Var<T>& x);
// Row-wise softmax / log-softmax (max-shifted, stable).
template <typename T>
Var<T> Softmax(const Var<T>& x);
template <typename T>
Var<T> LogSoftmax(const Var<T>& x);
// Element-wise PyTorch SmoothL1 of d = x - target: 0.5 d^2 / beta if |d| < beta,
// else |d| - 0.5 beta. beta > 0. Gradients flow into x and target.
template <typename T>
Var<T> SmoothL1(const Var<T>& x, const Var<T>& target, std::type_identity_t<T> beta);
// (n x 1), element i = x[rows[i], cols[i]]; repeated picks add their adjoints.
template <typename T>
Var<T> PickElements(const Var<T>& x, std::span<const int32_t> rows, std::span<const int32_t> cols);
// Element-wise max(0, margin - (positive - negative)): LaneGCN's max-margin
// confidence term for a (best mode, other mode) score pair.
template <typename T>
Var<T> MaxMargin(const Var<T>& positive, const Var<T>& negative, std::type_identity_t<T> margin);

}  // namespace ssli::nets
