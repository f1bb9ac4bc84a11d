#include "nets/precision.h"

#include "nets/isa.h"
#include "nets/kernels/kernels.h"

namespace ssli::nets {

const std::vector<PrecisionInfo>& AllPrecisions() {
  static const std::vector<PrecisionInfo> all = {{Precision::kFloat32, "f32"},
                                                 {Precision::kBfloat16, "bf16"}};
  return all;
}

const char* PrecisionName(Precision precision) {
  for (const PrecisionInfo& p : AllPrecisions()) {
    if (p.precision == precision) return p.name;
  }
  return "?";
}

bool ParsePrecision(const std::string& name, Precision* precision, std::string* error) {
  std::string names;
  for (const PrecisionInfo& p : AllPrecisions()) {
    if (name == p.name) {
      *precision = p.precision;
      return true;
    }
    names += names.empty() ? p.name : std::string(", ") + p.name;
  }
  *error = "unknown precision '" + name + "' (expected one of: " + names + ")";
  return false;
}

bool UsePrecision(Precision precision, std::string* error) {
  if (precision == Precision::kBfloat16 && !kernels::CpuHasBfloat16()) {
    *error =
        "bf16 needs a CPU with AVX512_BF16 (and no ISA cap below it); this one: " + DescribeIsa();
    return false;
  }
  kernels::SetGemmPrecision(precision == Precision::kBfloat16 ? kernels::GemmPrecision::kBfloat16
                                                              : kernels::GemmPrecision::kFloat32);
  return true;
}

Precision PrecisionInUse() {
  return kernels::CurrentGemmPrecision() == kernels::GemmPrecision::kBfloat16 ? Precision::kBfloat16
                                                                              : Precision::kFloat32;
}

PrecisionScope::PrecisionScope(Precision precision)
    : previous_(kernels::SetThreadGemmPrecision(precision == Precision::kBfloat16
                                                    ? kernels::ThreadGemmPrecision::kBfloat16
                                                    : kernels::ThreadGemmPrecision::kFloat32)) {}

PrecisionScope::~PrecisionScope() { kernels::SetThreadGemmPrecision(previous_); }

}  // namespace ssli::nets
