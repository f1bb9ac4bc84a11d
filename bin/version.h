// `ssli --version`: what this binary is, for bug reports and run records.
//
//   ssli 0.1.0 (git 68249ef0a1b2, Release build)
//   kernels x86-64-v4 (AVX-512), oneDNN 2.7.3 avx512_core_bf16, bf16 native
#pragma once

#include <string>

namespace ssli {

// Two lines: version, git commit (with "-dirty" for a modified tree) and
// build type; then the matrix-product library (oneDNN), its kernel ISA on
// this CPU and the bfloat16 support (nets/kernels/kernels.h).
std::string VersionText();

}  // namespace ssli
