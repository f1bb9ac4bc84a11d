#include "nets/ops_rows.h"

#include <algorithm>
#include <cstring>

#include "nets/kernels/kernels.h"

namespace ssli::nets {
namespace {

template <typename T>
struct GatherStep final : BackwardStep<T> {
  TensorRecord<T>* x;
  RowIndex index;
  int64_t cols;
  GatherStep(TensorRecord<T>* x, const RowIndex& index, int64_t cols)
      : x(x), index(index), cols(cols) {}
  void Backward() override {
    bool acc;
    if (T* dx = x->tape->AdjointForWrite(x, &acc)) {
      kernels::SegmentSumRows(index.num_rows, cols, this->output->adjoint, cols,
                              index.inverse_offsets, index.inverse_positions, dx, cols, acc);
    }
  }
};

template <typename T>
struct ScatterStep final : BackwardStep<T> {
  TensorRecord<T>* x;
  RowIndex index;
  int64_t cols;
  ScatterStep(TensorRecord<T>* x, const RowIndex& index, int64_t cols)
      : x(x), index(index), cols(cols) {}
  void Backward() override {
    bool acc;
    if (T* dx = x->tape->AdjointForWrite(x, &acc)) {
      kernels::GatherRows(index.size, cols, this->output->adjoint, cols, index.index, dx, cols,
                          acc);
    }
  }
};

// Concatenation along columns (by_rows = false) or rows; parts are arena arrays.
template <typename T>
struct ConcatStep final : BackwardStep<T> {
  TensorRecord<T>** parts;
  const int* widths;  // columns (by columns) or rows (by rows) of each part
  int count;
  int64_t rows, cols;  // of the output
  bool by_rows;
  ConcatStep(TensorRecord<T>** parts, const int* widths, int count, int64_t rows, int64_t cols,
             bool by_rows)
      : parts(parts), widths(widths), count(count), rows(rows), cols(cols), by_rows(by_rows) {}
  void Backward() override {
    const T* dy = this->output->adjoint;
    int64_t offset = 0;
    for (int p = 0; p < count; ++p) {
      bool acc;
      T* dx = parts[p]->tape->AdjointForWrite(parts[p], &acc);
      if (dx) {
        if (by_rows) {
          kernels::Scale(widths[p] * cols, T(1), dy + offset * cols, dx, acc);
        } else {
          for (int64_t r = 0; r < rows; ++r) {
            kernels::Scale(widths[p], T(1), dy + r * cols + offset, dx + r * widths[p], acc);
          }
        }
      }
      offset += widths[p];
    }
  }
};

template <typename T>
struct SliceStep final : BackwardStep<T> {
  TensorRecord<T>* x;
  int64_t rows, x_cols, begin, count;  // columns [begin, begin+count) of a rows x x_cols matrix
  SliceStep(TensorRecord<T>* x, int64_t rows, int64_t x_cols, int64_t begin, int64_t count)
      : x(x), rows(rows), x_cols(x_cols), begin(begin), count(count) {}
  void Backward() override {
    T* dx = x->tape->AdjointForAccumulate(x);
    if (!dx) return;
    const T* dy = this->output->adjoint;
    for (int64_t r = 0; r < rows; ++r) {
      kernels::Scale(count, T(1), dy + r * count, dx + r * x_cols + begin, true);
    }
  }
};

template <typename T>
Var<T> Concat(std::span<const Var<T>> parts, bool by_rows) {
  CHECK(!parts.empty()) << "Concat of nothing";
  Tape<T>* tape = parts[0].tape();
  int64_t rows = 0, cols = 0;
  bool grad = false;
  for (const Var<T>& p : parts) {
    CHECK(p.valid() && p.tape() == tape);
    if (by_rows) {
      CHECK_EQ(p.cols(), parts[0].cols()) << "ConcatRows: column counts differ";
      rows += p.rows();
    } else {
      CHECK_EQ(p.rows(), parts[0].rows()) << "ConcatColumns: row counts differ";
      cols += p.cols();
    }
    grad = grad || p.requires_grad();
  }
  if (by_rows)
    cols = parts[0].cols();
  else
    rows = parts[0].rows();
  Var<T> y = tape->NewResult(static_cast<int>(rows), static_cast<int>(cols), grad);
  T* out = y.mutable_value();
  int64_t offset = 0;
  for (const Var<T>& p : parts) {
    if (by_rows) {
      std::memcpy(out + offset * cols, p.value(), sizeof(T) * p.size());
      offset += p.rows();
    } else {
      for (int64_t r = 0; r < rows; ++r) {
        std::memcpy(out + r * cols + offset, p.value() + r * p.cols(), sizeof(T) * p.cols());
      }
      offset += p.cols();
    }
  }
  if (y.requires_grad()) {
    const int count = static_cast<int>(parts.size());
    auto** records = tape->template NewArray<TensorRecord<T>*>(count);
    int* widths = tape->template NewArray<int>(count);
    for (int i = 0; i < count; ++i) {
      records[i] = parts[i].record();
      widths[i] = by_rows ? parts[i].rows() : parts[i].cols();
    }
    tape->template Record<ConcatStep<T>>(y, records, widths, count, rows, cols, by_rows);
  }
  return y;
}

}  // namespace

template <typename T>
RowIndex MakeRowIndex(Tape<T>* tape, std::span<const int32_t> index, int num_rows) {
  CHECK_GE(num_rows, 0);
  RowIndex r;
  r.size = static_cast<int64_t>(index.size());
  r.num_rows = num_rows;
  int32_t* idx = tape->template NewArray<int32_t>(r.size);
  int32_t* offsets = tape->template NewArray<int32_t>(num_rows + 1);
  int32_t* positions = tape->template NewArray<int32_t>(r.size);
  std::memset(offsets, 0, sizeof(int32_t) * (num_rows + 1));
  for (int64_t i = 0; i < r.size; ++i) {
    CHECK(index[i] >= 0 && index[i] < num_rows)
        << "row index " << index[i] << " at " << i << " outside [0, " << num_rows << ")";
    idx[i] = index[i];
    ++offsets[index[i] + 1];
  }
  for (int k = 0; k < num_rows; ++k) offsets[k + 1] += offsets[k];
  // Counting sort keeps positions ascending within each row.
  int32_t* fill = tape->template Scratch<int32_t>(0, num_rows);
  // Not memcpy: with no rows `fill` is null, which memcpy may not be given.
  std::copy_n(offsets, num_rows, fill);
  for (int64_t i = 0; i < r.size; ++i) positions[fill[idx[i]]++] = static_cast<int32_t>(i);
  r.index = idx;
  r.inverse_offsets = offsets;
  r.inverse_positions = positions;
  return r;
}

template <typename T>
Var<T> GatherRows(const Var<T>& x, const RowIndex& index) {
  CHECK(x.valid());
  CHECK_EQ(x.rows(), index.num_rows) << "GatherRows: index is for " << index.num_rows << " rows";
  Tape<T>* tape = x.tape();
  Var<T> y = tape->NewResult(static_cast<int>(index.size), x.cols(), x.requires_grad());
  kernels::GatherRows(index.size, x.cols(), x.value(), x.cols(), index.index, y.mutable_value(),
                      x.cols(), false);
  if (y.requires_grad()) tape->template Record<GatherStep<T>>(y, x.record(), index, x.cols());
  return y;
}

template <typename T>
Var<T> ScatterAddRows(const Var<T>& x, const RowIndex& index) {
  CHECK(x.valid());
  CHECK_EQ(x.rows(), index.size) << "ScatterAddRows: index has " << index.size << " entries";
  Tape<T>* tape = x.tape();
  Var<T> y = tape->NewResult(index.num_rows, x.cols(), x.requires_grad());
  kernels::SegmentSumRows(index.num_rows, x.cols(), x.value(), x.cols(), index.inverse_offsets,
                          index.inverse_positions, y.mutable_value(), x.cols(), false);
  if (y.requires_grad()) tape->template Record<ScatterStep<T>>(y, x.record(), index, x.cols());
  return y;
}

template <typename T>
Var<T> ConcatColumns(std::span<const Var<T>> parts) {
  return Concat(parts, false);
}

template <typename T>
Var<T> ConcatRows(std::span<const Var<T>> parts) {
  return Concat(parts, true);
}

template <typename T>
Var<T> SliceColumns(const Var<T>& x, int begin, int count) {
  CHECK(x.valid());
  CHECK(begin >= 0 && count >= 0 && begin + count <= x.cols())
      << "SliceColumns [" << begin << ", " << begin + count << ") of " << x.cols();
  Tape<T>* tape = x.tape();
  Var<T> y = tape->NewResult(x.rows(), count, x.requires_grad());
  for (int r = 0; r < x.rows(); ++r) {
    std::memcpy(y.mutable_value() + static_cast<int64_t>(r) * count,
                x.value() + static_cast<int64_t>(r) * x.cols() + begin, sizeof(T) * count);
  }
  if (y.requires_grad()) {
    tape->template Record<SliceStep<T>>(y, x.record(), x.rows(), x.cols(), begin, count);
  }
  return y;
}

template <typename T>
Var<T> SliceRows(const Var<T>& x, int begin, int count) {
  CHECK(x.valid());
  CHECK(begin >= 0 && count >= 0 && begin + count <= x.rows())
      << "SliceRows [" << begin << ", " << begin + count << ") of " << x.rows();
  // Rows [begin, begin+count) of a row-major matrix are the columns
  // [begin*C, (begin+count)*C) of its 1-row view.
  const int cols = x.cols();
  Var<T> flat = SliceColumns(x.Reshape(1, static_cast<int>(x.size())), begin * cols, count * cols);
  return flat.Reshape(count, cols);
}

#define SSLI_INSTANTIATE_ROW_OPS(T)                                        \
  template RowIndex MakeRowIndex(Tape<T>*, std::span<const int32_t>, int); \
  template Var<T> GatherRows(const Var<T>&, const RowIndex&);              \
  template Var<T> ScatterAddRows(const Var<T>&, const RowIndex&);          \
  template Var<T> ConcatColumns(std::span<const Var<T>>);                  \
  template Var<T> ConcatRows(std::span<const Var<T>>);                     \
  template Var<T> SliceColumns(const Var<T>&, int, int);                   \
  template Var<T> SliceRows(const Var<T>&, int, int);

SSLI_INSTANTIATE_ROW_OPS(float)
SSLI_INSTANTIATE_ROW_OPS(double)

}  // namespace ssli::nets
