// Operands of an op's matrix products that may be shared between several
// products, for the bf16 precision of kernels::Gemm (nets/precision.h).
//
// Under bf16, kernels::Gemm rounds both operands of every product with
// k > 4 to bfloat16 on each call. An op that feeds one matrix to several
// products (an output adjoint to its dx and its dW product, a weight to
// every chunk of a graph convolution) declares it shared: it is rounded at
// most once, into storage the op provides (usually its scratch, after its
// own values: RoundedCopySize), on its first product that rounds. Rounding
// the same values once or per product gives the same bfloat16 values, so
// every product keeps its bits; only the rounding work shrinks
// (docs/kernels.md). Under f32, and for double, GemmShared is kernels::Gemm.
//
//   T* dz = tape->Scratch<T>(slot, n + RoundedCopySize<T>(n));
//   const ProductOperand<T> dy(dz, rows, out, out, RoundedCopyAfter(dz, n));
//   GemmShared(false, false, rows, in, out, T(1), dy, ProductOperand<T>(w, out, in, in),
//              T(0), dx, in);  // dx = dy w
//   GemmShared(true, false, out, in, rows, T(1), dy, ProductOperand<T>(x, rows, in, in),
//              T(1), dw, in);  // dw += dy^T x, dy rounded once for both
#pragma once

#include <cstdint>

namespace ssli::nets {

// True when kernels::Gemm with inner dimension k rounds T operands to
// bfloat16 (float under bf16 precision, k > 4; never for double).
template <typename T>
bool ProductRoundsToBfloat16(int64_t k);

// T values that hold a bfloat16 copy of `count` values when float products
// round (bf16 precision); 0 otherwise (f32, and double, never rounded).
template <typename T>
int64_t RoundedCopySize(int64_t count);
// The bfloat16 storage after the first `values` T's of `buffer`.
template <typename T>
uint16_t* RoundedCopyAfter(T* buffer, int64_t values) {
  return reinterpret_cast<uint16_t*>(buffer + values);
}

// A stored rows x cols row-major matrix (leading dimension ld) that a
// product reads as its A or B operand.
template <typename T>
class ProductOperand {
 public:
  // Not shared: each product rounds it itself (if it rounds).
  ProductOperand(const T* values, int64_t rows, int64_t cols, int64_t ld)
      : values_(values), rows_(rows), cols_(cols), ld_(ld) {}
  // Shared: rounded once, into `storage` (rows * cols bfloat16 values, or
  // RoundedCopySize<T>(rows * cols) T's), which must stay untouched while
  // this operand is in use.
  ProductOperand(const T* values, int64_t rows, int64_t cols, int64_t ld, uint16_t* storage)
      : values_(values), rows_(rows), cols_(cols), ld_(ld), storage_(storage) {}

  // Given only in bfloat16 (`rounded`: rows x cols, dense), written by a
  // producer that rounds as it computes (kernels.h): for products that
  // round (ProductRoundsToBfloat16 of their k; GemmShared checks).
  static ProductOperand Bfloat16Only(const uint16_t* rounded, int64_t rows, int64_t cols) {
    ProductOperand operand(nullptr, rows, cols, cols, const_cast<uint16_t*>(rounded));
    operand.rounded_ = true;
    return operand;
  }

  const T* values() const { return values_; }
  int64_t rows() const { return rows_; }
  int64_t cols() const { return cols_; }
  int64_t ld() const { return ld_; }
  // The bfloat16 copy (rows x cols, dense), made on the first call; null
  // for an operand that is not shared.
  const uint16_t* Rounded() const;

 private:
  const T* values_;
  int64_t rows_, cols_, ld_;
  uint16_t* storage_ = nullptr;
  mutable bool rounded_ = false;
};

// kernels::Gemm(trans_a, trans_b, m, n, k, alpha, a, b, beta, c, ldc) with
// shared operands rounded once. a is the stored (trans_a ? k x m : m x k)
// matrix, b the stored (trans_b ? n x k : k x n) one (checked).
template <typename T>
void GemmShared(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, T alpha,
                const ProductOperand<T>& a, const ProductOperand<T>& b, T beta, T* c, int64_t ldc);

// Under bf16 precision, `count` float values (a trained model's weights,
// nets/parameters.h) rounded to bfloat16 once, for every product that reads
// them while this object lives, instead of in every forward pass
// (kernels::HoldBfloat16Copy); under f32 it does nothing. The values must
// not change while it lives.
class FixedBfloat16Weights {
 public:
  FixedBfloat16Weights(const float* values, int64_t count);
  ~FixedBfloat16Weights();
  FixedBfloat16Weights(const FixedBfloat16Weights&) = delete;
  FixedBfloat16Weights& operator=(const FixedBfloat16Weights&) = delete;

 private:
  const float* values_;
  int64_t count_;
  bool held_;
};

}  // namespace ssli::nets
