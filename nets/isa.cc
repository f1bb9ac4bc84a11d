#include "nets/isa.h"

#include <fstream>
#include <sstream>

#include "nets/kernels/kernels.h"
#include "nets/precision.h"

namespace ssli::nets {
namespace {

// The model name and the SIMD flags that matter here, or "unknown".
std::string CpuModel() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string model = "unknown", flags;
  for (std::string line; std::getline(cpuinfo, line);) {
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string value = line.substr(colon + 1);
    if (!value.empty() && value[0] == ' ') value.erase(0, 1);
    if (model == "unknown" && line.rfind("model name", 0) == 0) model = value;
    if (flags.empty() && line.rfind("flags", 0) == 0) flags = " " + value + " ";
    if (model != "unknown" && !flags.empty()) break;
  }
  std::string simd;
  for (const char* flag : {"avx2", "fma", "avx512f", "avx512_bf16", "amx_bf16"}) {
    if (flags.find(std::string(" ") + flag + " ") != std::string::npos) {
      simd += simd.empty() ? flag : std::string(" ") + flag;
    }
  }
  return model + " (" + (simd.empty() ? "no avx2" : simd) + ")";
}

}  // namespace

std::string DescribeIsa() {
  std::ostringstream out;
  out << "cpu " << CpuModel() << "; " << kernels::IsaDescription() << "; gemm "
      << kernels::GemmBackend() << "; precision " << PrecisionName(PrecisionInUse());
  return out.str();
}

}  // namespace ssli::nets
