// Per-thread partial column sums reduced in a fixed thread order, so that a
// parallel reduction gives the same bits on every run with the same thread
// count. Internal to the kernels library.
#pragma once

#include <cstdint>
#include <vector>

namespace ssli::nets::kernels::internal {

template <typename T>
class PartialColumnSums {
 public:
  // Room for `sums` arrays of `cols` values per thread, zeroed.
  PartialColumnSums(int threads, int sums, int64_t cols)
      : threads_(threads), sums_(sums), cols_(cols) {
    std::vector<T>& storage = Storage();
    storage.assign(static_cast<size_t>(threads) * sums * cols, T(0));
    data_ = storage.data();
  }
  // The `which`-th partial array of thread `thread`.
  T* Get(int thread, int which) {
    return data_ + (static_cast<int64_t>(thread) * sums_ + which) * cols_;
  }
  // out[c] += sum over threads of Get(t, which)[c], threads in order.
  void ReduceInto(int which, T* out) {
    for (int t = 0; t < threads_; ++t) {
      const T* p = Get(t, which);
      for (int64_t c = 0; c < cols_; ++c) out[c] += p[c];
    }
  }

 private:
  static std::vector<T>& Storage() {
    thread_local std::vector<T> storage;
    return storage;
  }
  int threads_;
  int sums_;
  int64_t cols_;
  T* data_;
};

}  // namespace ssli::nets::kernels::internal
