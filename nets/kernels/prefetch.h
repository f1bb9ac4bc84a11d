// Software prefetch for the row gathers and scatters of the kernels
// (elementwise.cc, bfloat16.cc): their rows are addressed through an index
// (a lane graph's neighbours, an actor's lanes), so the hardware prefetcher
// cannot follow them, and each row's first touch waits for memory. Asking
// for the rows of a later iteration now overlaps those misses with the
// current row's work; it changes no value. Internal to the ISA kernels.
#pragma once

#include <cstdint>

namespace ssli::nets::kernels::internal {

// How many rows ahead the gathers ask for their rows: measured on the
// SUMO batch's inference step (nets_train_bench --mode=infer), docs/kernels.md.
constexpr int64_t kPrefetchRows = 8;

// Every cache line of one row of `cols` values, for reading (or, with
// kForWriting, for a read-modify-write).
template <bool kForWriting = false, typename T>
inline void PrefetchRow(const T* row, int64_t cols) {
  constexpr int64_t kLine = 64 / static_cast<int64_t>(sizeof(T));
  for (int64_t c = 0; c < cols; c += kLine) __builtin_prefetch(row + c, kForWriting ? 1 : 0);
}

}  // namespace ssli::nets::kernels::internal
