// --precision of `ssli train`, `ssli eval` and `ssli ablate`
// (nets/precision.h): f32 (default) or bf16 mixed precision. The flag itself
// is defined in bin/common_flags.cc.
#pragma once

#include <string>

namespace ssli {

// Parses --precision and makes this process's products use it; false with
// the reason (an unknown name, or bf16 on a CPU without native bf16).
bool ApplyPrecisionFlag(std::string* error);

}  // namespace ssli
