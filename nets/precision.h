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
// Per-op precision: a PrecisionScope runs the products its thread calls in
// a chosen precision, whatever the process's; every op recorded on a tape
// inside it runs its backward products in the same precision (the tape
// tags each step with the precision of its forward, tape.h). Under bf16,
// the products that stay float32 are:
//   - every product of the header (nets/header.cc: the K regressions, and
//     the confidence branch: AttDest's dist and agt layers, cls), forward
//     and backward. Its outputs are what the losses and the metrics read:
//     each mode's endpoint offsets in metres (30-50 m, which bfloat16's
//     8-bit mantissa rounds to 0.1-0.2 m) and the scores that rank the
//     modes (minFDE_1, the classification loss's margins), small
//     differences of large numbers computed from those endpoints. With
//     only the confidence branch in float32, bf16 training still broke the
//     mode ranking of some seeds; with the whole header it did not
//     (docs/kernels.md, "bf16 accuracy"). About 1.5 % of a step's GEMM
//     work.
//
//   std::string error;
//   Precision precision;
//   if (!ParsePrecision("bf16", &precision, &error) || !UsePrecision(precision, &error)) ...
//   {
//     const PrecisionScope f32(Precision::kFloat32);
//     ...  // products (and their backward) in float32
//   }
#pragma once

#include <string>
#include <vector>

#include "nets/kernels/kernels.h"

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
// The precision of this thread's next products: its innermost
// PrecisionScope's, else the process's.
Precision PrecisionInUse();

// Runs this thread's products in `precision` while it lives (see the
// header comment); scopes nest, and each thread has its own (the shards of
// nets/sharded_step.h run their forward and backward on their own thread).
// No CPU check: float32 always runs, and bf16 inside a scope is for tests
// and callers that checked UsePrecision.
class PrecisionScope {
 public:
  explicit PrecisionScope(Precision precision);
  ~PrecisionScope();
  PrecisionScope(const PrecisionScope&) = delete;
  PrecisionScope& operator=(const PrecisionScope&) = delete;

 private:
  kernels::ThreadGemmPrecision previous_;
};

}  // namespace ssli::nets
