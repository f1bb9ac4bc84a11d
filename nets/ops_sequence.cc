#include "nets/ops_sequence.h"

#include <cstring>

#include "nets/kernels/kernels.h"

namespace ssli::nets {
namespace {

template <typename T>
struct Im2ColStep final : BackwardStep<T> {
  TensorRecord<T>* x;
  int sequences, steps, out_steps, channels, kernel, stride, padding;
  Im2ColStep(TensorRecord<T>* x, int sequences, int steps, int out_steps, int channels, int kernel,
             int stride, int padding)
      : x(x),
        sequences(sequences),
        steps(steps),
        out_steps(out_steps),
        channels(channels),
        kernel(kernel),
        stride(stride),
        padding(padding) {}
  void Backward() override {
    bool acc;
    T* dx = x->tape->AdjointForWrite(x, &acc);
    if (!dx) return;
    kernels::Col2Im1d(sequences, steps, channels, kernel, stride, padding, out_steps,
                      this->output->adjoint, dx, acc);
  }
};

template <typename T>
void UpsampleForward(const T* x, int sequences, int steps, int channels, T* y) {
  for (int n = 0; n < sequences; ++n) {
    const T* xs = x + static_cast<int64_t>(n) * steps * channels;
    T* ys = y + static_cast<int64_t>(n) * 2 * steps * channels;
    for (int i = 0; i < steps; ++i) {
      const T* cur = xs + static_cast<int64_t>(i) * channels;
      const T* prev = xs + static_cast<int64_t>(i > 0 ? i - 1 : 0) * channels;
      const T* next = xs + static_cast<int64_t>(i + 1 < steps ? i + 1 : steps - 1) * channels;
      T* even = ys + static_cast<int64_t>(2 * i) * channels;
      T* odd = even + channels;
      for (int c = 0; c < channels; ++c) {
        even[c] = T(0.25) * prev[c] + T(0.75) * cur[c];
        odd[c] = T(0.75) * cur[c] + T(0.25) * next[c];
      }
    }
  }
}

template <typename T>
struct UpsampleStep final : BackwardStep<T> {
  TensorRecord<T>* x;
  int sequences, steps, channels;
  UpsampleStep(TensorRecord<T>* x, int sequences, int steps, int channels)
      : x(x), sequences(sequences), steps(steps), channels(channels) {}
  void Backward() override {
    bool acc;
    T* dx = x->tape->AdjointForWrite(x, &acc);
    if (!dx) return;
    if (!acc) std::memset(dx, 0, sizeof(T) * x->size);
    const T* dy = this->output->adjoint;
    for (int n = 0; n < sequences; ++n) {
      T* dxs = dx + static_cast<int64_t>(n) * steps * channels;
      const T* dys = dy + static_cast<int64_t>(n) * 2 * steps * channels;
      for (int i = 0; i < steps; ++i) {
        T* cur = dxs + static_cast<int64_t>(i) * channels;
        T* prev = dxs + static_cast<int64_t>(i > 0 ? i - 1 : 0) * channels;
        T* next = dxs + static_cast<int64_t>(i + 1 < steps ? i + 1 : steps - 1) * channels;
        const T* even = dys + static_cast<int64_t>(2 * i) * channels;
        const T* odd = even + channels;
        for (int c = 0; c < channels; ++c) {
          prev[c] += T(0.25) * even[c];
          cur[c] += T(0.75) * even[c] + T(0.75) * odd[c];
          next[c] += T(0.25) * odd[c];
        }
      }
    }
  }
};

}  // namespace

int ConvOutputSteps(int steps, int kernel, int stride, int padding) {
  return (steps + 2 * padding - kernel) / stride + 1;
}

template <typename T>
Var<T> Im2Col1d(const Var<T>& x, int steps, int kernel, int stride, int padding) {
  CHECK(x.valid());
  CHECK(steps > 0 && kernel > 0 && stride > 0 && padding >= 0);
  CHECK_EQ(x.rows() % steps, 0) << "Im2Col1d: " << x.rows() << " rows, " << steps << " steps";
  const int sequences = x.rows() / steps;
  const int out_steps = ConvOutputSteps(steps, kernel, stride, padding);
  CHECK_GT(out_steps, 0);
  const int channels = x.cols();
  Tape<T>* tape = x.tape();
  Var<T> y = tape->NewResult(sequences * out_steps, channels * kernel, x.requires_grad());
  kernels::Im2Col1d(sequences, steps, channels, kernel, stride, padding, out_steps, x.value(),
                    y.mutable_value());
  if (y.requires_grad()) {
    tape->template Record<Im2ColStep<T>>(y, x.record(), sequences, steps, out_steps, channels,
                                         kernel, stride, padding);
  }
  return y;
}

template <typename T>
Var<T> Upsample2x(const Var<T>& x, int steps) {
  CHECK(x.valid());
  CHECK_GT(steps, 0);
  CHECK_EQ(x.rows() % steps, 0) << "Upsample2x: " << x.rows() << " rows, " << steps << " steps";
  const int sequences = x.rows() / steps;
  Tape<T>* tape = x.tape();
  Var<T> y = tape->NewResult(2 * x.rows(), x.cols(), x.requires_grad());
  UpsampleForward(x.value(), sequences, steps, x.cols(), y.mutable_value());
  if (y.requires_grad()) {
    tape->template Record<UpsampleStep<T>>(y, x.record(), sequences, steps, x.cols());
  }
  return y;
}

template Var<float> Im2Col1d(const Var<float>&, int, int, int, int);
template Var<double> Im2Col1d(const Var<double>&, int, int, int, int);
template Var<float> Upsample2x(const Var<float>&, int);
template Var<double> Upsample2x(const Var<double>&, int);

}  // namespace ssli::nets
