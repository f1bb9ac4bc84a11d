// What the nets kernels run on, for `ssli --version`, logs and benchmarks:
//
//   DescribeIsa() == "cpu AMD EPYC family 25 model 17 (avx2 fma avx512f
//   avx512_bf16); kernels x86-64-v4 (AVX-512), oneDNN 2.6.3
//   avx512_core_bf16, bf16 native; gemm onednn; precision f32"
#pragma once

#include <istream>
#include <string>

namespace ssli::nets {

// One line: the CPU model and its vector extensions (from /proc/cpuinfo),
// the kernels' instruction set (nets/kernels/kernels.h), the GEMM backend
// and the precision in use (nets/precision.h).
std::string DescribeIsa();

// The first processor of a /proc/cpuinfo text: "<model name> family F
// model M (<flags among avx2 fma avx512f avx512_bf16 amx_bf16>)". Family and
// model tell machines apart that share a model name ("AMD EPYC" is both the
// Zen 4 of family 25 model 17 and a Zen 5, family 26: docs/kernels.md), so
// every benchmark figure carries them.
std::string DescribeCpuInfo(std::istream& cpuinfo);

}  // namespace ssli::nets
