// The arithmetic precision of the network's products: `--precision` of
// `ssli train`, `ssli eval` and `ssli ablate`.
//
//   f32   float32 products (the default).
//   bf16  mixed precision: every product with an inner dimension > 4 rounds
//         its two operands to bfloat16 and accumulates in float32 (oneDNN's
//         bf16 matmul); weights, activations, gradients and Adam's state
//         stay float32. About 2x the GEMM rate of f32 on CPUs with
//         AVX512_BF16 (docs/kernels.md); refused on other CPUs, where oneDNN
//         would emulate it more slowly than f32.
// Gradient checks run in double and are never affected.
//
//   std::string error;
//   Precision precision;
//   if (!ParsePrecision("bf16", &precision, &error) || !UsePrecision(precision, &error)) ...
#pragma once

#include <string>
#include <vector>

namespace ssli::nets {

enum class Precision { kFloat32, kBfloat16 };

struct PrecisionInfo {
  Precision precision;
  const char* name;  // the flag value
};
// Every precision, in the order `--help` lists them.
const std::vector<PrecisionInfo>& AllPrecisions();

const char* PrecisionName(Precision precision);
// false (and the accepted names in *error) for an unknown name.
bool ParsePrecision(const std::string& name, Precision* precision, std::string* error);

// Makes every later float product of this process use `precision`. false,
// with the reason, if the CPU cannot run it natively (bf16 without
// AVX512_BF16, or with the ISA capped below it). Call before starting
// threads.
bool UsePrecision(Precision precision, std::string* error);
Precision PrecisionInUse();

}  // namespace ssli::nets
