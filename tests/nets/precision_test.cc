// nets/precision.h and nets/isa.h: parsing, the refusal of bf16 without
// native support, and the instruction set the kernels report.
#include "nets/precision.h"

#include <cstdlib>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "nets/isa.h"
#include "nets/kernels/kernels.h"

namespace ssli::nets {
namespace {

TEST(PrecisionTest, ParsesEveryNameAndRejectsOthers) {
  for (const PrecisionInfo& p : AllPrecisions()) {
    Precision parsed =
        p.precision == Precision::kFloat32 ? Precision::kBfloat16 : Precision::kFloat32;
    std::string error;
    ASSERT_TRUE(ParsePrecision(p.name, &parsed, &error)) << error;
    EXPECT_EQ(parsed, p.precision);
    EXPECT_STREQ(PrecisionName(parsed), p.name);
  }
  Precision parsed;
  std::string error;
  EXPECT_FALSE(ParsePrecision("fp16", &parsed, &error));
  EXPECT_NE(error.find("'fp16'"), std::string::npos) << error;
  EXPECT_NE(error.find("f32, bf16"), std::string::npos) << error;
}

TEST(PrecisionTest, Bfloat16IsUsedWhereNativeAndRefusedElsewhere) {
  std::string error;
  const bool native = kernels::CpuHasBfloat16();
  EXPECT_EQ(UsePrecision(Precision::kBfloat16, &error), native) << error;
  if (native) {
    EXPECT_EQ(PrecisionInUse(), Precision::kBfloat16);
    EXPECT_NE(DescribeIsa().find("precision bf16"), std::string::npos) << DescribeIsa();
  } else {
    EXPECT_NE(error.find("AVX512_BF16"), std::string::npos) << error;
    EXPECT_EQ(PrecisionInUse(), Precision::kFloat32);
  }
  ASSERT_TRUE(UsePrecision(Precision::kFloat32, &error)) << error;
  EXPECT_EQ(PrecisionInUse(), Precision::kFloat32);
}

TEST(IsaTest, KernelsRunAvx512ExactlyWhenTheCpuHasItAndNothingCapsIt) {
  __builtin_cpu_init();
  const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                      __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                      __builtin_cpu_supports("avx512vl");
  const char* cap = std::getenv("SSLI_MAX_CPU_ISA");
  const bool capped = cap != nullptr && std::string(cap) == "AVX2";
  const std::string isa = DescribeIsa();
  EXPECT_NE(isa.find(avx512 && !capped ? "kernels x86-64-v4" : "kernels x86-64-v3"),
            std::string::npos)
      << isa;
  EXPECT_NE(isa.find("oneDNN 2."), std::string::npos) << isa;
  if (capped) {
    // oneDNN is capped with our kernels: it reports AVX2 and no native bf16.
    EXPECT_NE(isa.find(" avx2, bf16 none"), std::string::npos) << isa;
    EXPECT_FALSE(kernels::CpuHasBfloat16());
  }
}

TEST(IsaTest, CpuDescriptionIsTheFirstProcessorsModelFamilyAndVectorFlags) {
  std::istringstream two_processors(
      "processor\t: 0\n"
      "vendor_id\t: AuthenticAMD\n"
      "cpu family\t: 25\n"
      "model\t\t: 17\n"
      "model name\t: AMD EPYC\n"
      "flags\t\t: fpu sse avx fma avx2 avx512f avx512dq avx512_bf16 avx512_vnni\n"
      "\n"
      "processor\t: 1\n"
      "cpu family\t: 26\n"
      "model\t\t: 2\n"
      "model name\t: Other\n"
      "flags\t\t: fpu amx_bf16\n");
  EXPECT_EQ(DescribeCpuInfo(two_processors),
            "AMD EPYC family 25 model 17 (avx2 fma avx512f avx512_bf16)");
  // No family lines (a non-x86 kernel) and no vector flags.
  std::istringstream bare("processor\t: 0\nmodel name\t: Some CPU\nflags\t\t: fpu sse2\n");
  EXPECT_EQ(DescribeCpuInfo(bare), "Some CPU (no avx2)");
  std::istringstream empty("");
  EXPECT_EQ(DescribeCpuInfo(empty), "unknown (no avx2)");
}

}  // namespace
}  // namespace ssli::nets
