// What the nets kernels run on, for `ssli --version`, logs and benchmarks:
//
//   DescribeIsa() == "cpu AMD EPYC (avx512f avx512_bf16); kernels
//   x86-64-v4 (AVX-512), oneDNN 2.6.3 avx512_core_bf16, bf16 native;
//   gemm onednn; precision f32"
#pragma once

#include <string>

namespace ssli::nets {

// One line: the CPU model and its vector extensions (from /proc/cpuinfo),
// the kernels' instruction set (nets/kernels/kernels.h), the GEMM backend
// and the precision in use (nets/precision.h).
std::string DescribeIsa();

}  // namespace ssli::nets
