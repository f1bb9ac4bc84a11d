#include "nets/product_operand.h"

#include <type_traits>

#include <glog/logging.h>

#include "nets/kernels/kernels.h"

namespace ssli::nets {

template <>
bool ProductRoundsToBfloat16<float>(int64_t k) {
  return kernels::GemmRoundsToBfloat16(k);
}
template <>
bool ProductRoundsToBfloat16<double>(int64_t) {
  return false;
}

template <>
int64_t RoundedCopySize<float>(int64_t count) {
  return kernels::CurrentGemmPrecision() == kernels::GemmPrecision::kBfloat16 ? (count + 1) / 2 : 0;
}
template <>
int64_t RoundedCopySize<double>(int64_t) {
  return 0;
}

template <typename T>
const uint16_t* ProductOperand<T>::Rounded() const {
  if (storage_ == nullptr) return nullptr;
  if (!rounded_) {
    if constexpr (std::is_same_v<T, float>) {
      // A dense matrix inside a held array (FixedBfloat16Weights) is
      // already rounded.
      if (ld_ == cols_) {
        if (const uint16_t* held = kernels::HeldBfloat16Copy(values_, rows_, cols_, ld_)) {
          return held;
        }
      }
      kernels::RoundToBfloat16(rows_, cols_, values_, ld_, storage_);
    } else {
      LOG(FATAL) << "double operands are never rounded";
    }
    rounded_ = true;
  }
  return storage_;
}

template <typename T>
void GemmShared(bool trans_a, bool trans_b, int64_t m, int64_t n, int64_t k, T alpha,
                const ProductOperand<T>& a, const ProductOperand<T>& b, T beta, T* c, int64_t ldc) {
  CHECK(a.rows() == (trans_a ? k : m) && a.cols() == (trans_a ? m : k))
      << "GemmShared: A is " << a.rows() << "x" << a.cols() << " for m=" << m << " k=" << k;
  CHECK(b.rows() == (trans_b ? n : k) && b.cols() == (trans_b ? k : n))
      << "GemmShared: B is " << b.rows() << "x" << b.cols() << " for k=" << k << " n=" << n;
  if constexpr (std::is_same_v<T, float>) {
    if (m > 0 && n > 0 && kernels::GemmRoundsToBfloat16(k)) {
      const uint16_t* a16 = a.Rounded();
      const uint16_t* b16 = b.Rounded();
      kernels::GemmBfloat16(trans_a, trans_b, m, n, k, alpha, {a.values(), a16, a.ld()},
                            {b.values(), b16, b.ld()}, beta, c, ldc);
      return;
    }
  }
  if (m == 0 || n == 0) return;  // as kernels::Gemm
  CHECK(a.values() != nullptr && b.values() != nullptr)
      << "GemmShared: a bfloat16-only operand in a product that does not round (k=" << k << ")";
  kernels::Gemm(trans_a, trans_b, m, n, k, alpha, a.values(), a.ld(), b.values(), b.ld(), beta, c,
                ldc);
}

FixedBfloat16Weights::FixedBfloat16Weights(const float* values, int64_t count)
    : values_(values),
      count_(count),
      held_(kernels::CurrentGemmPrecision() == kernels::GemmPrecision::kBfloat16) {
  if (held_) kernels::HoldBfloat16Copy(values_, count_);
}
FixedBfloat16Weights::~FixedBfloat16Weights() {
  if (held_) kernels::ReleaseBfloat16Copy(values_, count_);
}

template class ProductOperand<float>;
template class ProductOperand<double>;
template void GemmShared(bool, bool, int64_t, int64_t, int64_t, float, const ProductOperand<float>&,
                         const ProductOperand<float>&, float, float*, int64_t);
template void GemmShared(bool, bool, int64_t, int64_t, int64_t, double,
                         const ProductOperand<double>&, const ProductOperand<double>&, double,
                         double*, int64_t);

}  // namespace ssli::nets
