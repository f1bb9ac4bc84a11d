// RoundToBfloat16 of isa_kernels.h: the operand rounding of bf16 products
// (gemm.cc), and the producers that write a product's bfloat16 operand
// directly (kernels.h; Im2Col1dToBfloat16 is in sequence.cc), one copy per
// instruction set; one row at a time through bfloat16_row.h.
#include <cstdint>
#include <cstring>
#include <vector>

#include "nets/kernels/bfloat16_row.h"
#include "nets/kernels/isa_kernels.h"
#include "nets/kernels/parallel_loops.h"
#include "nets/kernels/prefetch.h"

namespace ssli::nets::kernels::SSLI_KERNEL_ISA {
namespace {

using internal::kPrefetchRows;
using internal::PrefetchRow;
using internal::RoundRow;

}  // namespace

void RoundToBfloat16(int64_t rows, int64_t cols, const float* src, int64_t ld, uint16_t* dst) {
  RoundRowsToBfloat16(rows, cols, src, ld, dst, cols);
}

void RoundRowsToBfloat16(int64_t rows, int64_t cols, const float* src, int64_t lds, uint16_t* dst,
                         int64_t ldd) {
  internal::ForEach(internal::Parallel(rows * cols), rows,
                    [&](int64_t r) { RoundRow(cols, src + r * lds, dst + r * ldd); });
}

// The float sums of SegmentSumRows (elementwise.cc: the first term copied,
// the others added in edge order), each row rounded once complete.
void SegmentSumRowsToBfloat16(int64_t rows, int64_t cols, const float* src, int64_t lds,
                              const int32_t* offsets, const int32_t* index, uint16_t* dst,
                              int64_t ldd) {
  const int64_t work = (static_cast<int64_t>(offsets[rows]) + rows) * cols;
  internal::ForRanges(internal::Parallel(work), rows, [&](int64_t first_row, int64_t last_row) {
    thread_local std::vector<float> sum;
    if (sum.size() < static_cast<size_t>(cols)) sum.resize(cols);
    float* d = sum.data();
    for (int64_t r = first_row; r < last_row; ++r) {
      // The source rows are scattered (prefetch.h).
      if (r + kPrefetchRows < rows) {
        for (int32_t p = offsets[r + kPrefetchRows]; p < offsets[r + kPrefetchRows + 1]; ++p)
          PrefetchRow(src + static_cast<int64_t>(index[p]) * lds, cols);
      }
      uint16_t* out = dst + r * ldd;
      int32_t e = offsets[r];
      const int32_t end = offsets[r + 1];
      if (e == end) {
        std::memset(out, 0, sizeof(uint16_t) * cols);  // +0.0f rounds to 0x0000
        continue;
      }
      const float* first = src + static_cast<int64_t>(index[e]) * lds;
      if (end - e == 1) {
        RoundRow(cols, first, out);
        continue;
      }
      std::memcpy(d, first, sizeof(float) * cols);
      for (++e; e < end; ++e) {
        const float* s = src + static_cast<int64_t>(index[e]) * lds;
#pragma omp simd
        for (int64_t c = 0; c < cols; ++c) d[c] += s[c];
      }
      RoundRow(cols, d, out);
    }
  });
}

}  // namespace ssli::nets::kernels::SSLI_KERNEL_ISA
