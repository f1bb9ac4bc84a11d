// Row gathers and scatters, concatenation and slicing on the tape.
//
// A RowIndex is a list of row numbers into a matrix of `num_rows` rows plus
// its inverse (for every row, the positions that name it), built once in the
// tape's arena. With it GatherRows and ScatterAddRows (PyTorch's index_add)
// run forward and backward as parallel, deterministic compressed-row sums
// (no atomics); repeated indices are summed in position order and an empty
// index gives an empty gather / an all-zero scatter.
//
//   RowIndex idx = MakeRowIndex(&tape, {2, 0, 2}, /*num_rows=*/3);
//   Var<float> g = GatherRows(x, idx);          // rows x[2], x[0], x[2]
//   Var<float> s = ScatterAddRows(g, idx);      // row 2 = 2 x[2], row 0 = x[0], row 1 = 0
#pragma once

#include <cstdint>
#include <initializer_list>
#include <span>
#include <vector>

#include "nets/tape.h"

namespace ssli::nets {

struct RowIndex {
  const int32_t* index = nullptr;  // (size) rows in [0, num_rows)
  int64_t size = 0;
  int32_t num_rows = 0;
  const int32_t* inverse_offsets = nullptr;    // (num_rows + 1)
  const int32_t* inverse_positions = nullptr;  // (size): positions naming row r at
                                               // [inverse_offsets[r], inverse_offsets[r+1])
};

// CHECKs that every index lies in [0, num_rows). Memory lives until tape->Reset().
template <typename T>
RowIndex MakeRowIndex(Tape<T>* tape, std::span<const int32_t> index, int num_rows);

// y (index.size x C), y[i] = x[index[i]]; x has index.num_rows rows.
template <typename T>
Var<T> GatherRows(const Var<T>& x, const RowIndex& index);
// y (index.num_rows x C), y[r] = sum of x[i] over i with index[i] == r; x has index.size rows.
template <typename T>
Var<T> ScatterAddRows(const Var<T>& x, const RowIndex& index);

// Side by side (same rows) / stacked (same columns).
template <typename T>
Var<T> ConcatColumns(std::span<const Var<T>> parts);
template <typename T>
Var<T> ConcatRows(std::span<const Var<T>> parts);
template <typename T>
Var<T> ConcatColumns(std::initializer_list<Var<T>> parts) {
  return ConcatColumns(std::span<const Var<T>>(parts.begin(), parts.size()));
}
template <typename T>
Var<T> ConcatRows(std::initializer_list<Var<T>> parts) {
  return ConcatRows(std::span<const Var<T>>(parts.begin(), parts.size()));
}
// Columns [begin, begin + count) / rows [begin, begin + count).
template <typename T>
Var<T> SliceColumns(const Var<T>& x, int begin, int count);
template <typename T>
Var<T> SliceRows(const Var<T>& x, int begin, int count);

}  // namespace ssli::nets
