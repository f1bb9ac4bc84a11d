#include "nets/isa.h"

#include <fstream>
#include <sstream>

#include "nets/kernels/kernels.h"
#include "nets/precision.h"

namespace ssli::nets {

std::string DescribeCpuInfo(std::istream& cpuinfo) {
  std::string model = "unknown", family, model_number, flags;
  for (std::string line; std::getline(cpuinfo, line);) {
    const size_t colon = line.find(':');
    if (colon == std::string::npos) {
      if (!model_number.empty() || !flags.empty()) break;  // the first processor's block ended
      continue;
    }
    std::string key = line.substr(0, colon);
    key.erase(key.find_last_not_of(" \t") + 1);
    std::string value = line.substr(colon + 1);
    if (!value.empty() && value[0] == ' ') value.erase(0, 1);
    if (model == "unknown" && key == "model name") model = value;
    if (family.empty() && key == "cpu family") family = value;
    if (model_number.empty() && key == "model") model_number = value;
    if (flags.empty() && key == "flags") flags = " " + value + " ";
  }
  std::string simd;
  for (const char* flag : {"avx2", "fma", "avx512f", "avx512_bf16", "amx_bf16"}) {
    if (flags.find(std::string(" ") + flag + " ") != std::string::npos) {
      simd += simd.empty() ? flag : std::string(" ") + flag;
    }
  }
  std::string out = model;
  if (!family.empty() && !model_number.empty()) {
    out += " family " + family + " model " + model_number;
  }
  return out + " (" + (simd.empty() ? "no avx2" : simd) + ")";
}

std::string DescribeIsa() {
  std::ostringstream out;
  std::ifstream cpuinfo("/proc/cpuinfo");
  out << "cpu " << DescribeCpuInfo(cpuinfo) << "; " << kernels::IsaDescription() << "; gemm "
      << kernels::GemmBackend() << "; precision " << PrecisionName(PrecisionInUse());
  return out.str();
}

}  // namespace ssli::nets
