#include "tools/random_stream.h"

#include <cmath>
#include <numbers>

#include <glog/logging.h>

namespace ssli::tools {

uint64_t MixSeed(uint64_t a, uint64_t b) {
  uint64_t state = a;
  uint64_t mixed_a = io::SplitMix64(&state);
  state = mixed_a ^ (b * 0xd1342543de82ef95ULL + 0x632be59bd9b4e019ULL);
  return io::SplitMix64(&state);
}

double RandomStream::Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

double RandomStream::Normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  // 1 - Uniform() is in (0, 1], so the log is finite.
  const double radius = std::sqrt(-2.0 * std::log(1.0 - Uniform()));
  const double angle = 2.0 * std::numbers::pi * Uniform();
  spare_normal_ = radius * std::sin(angle);
  has_spare_normal_ = true;
  return radius * std::cos(angle);
}

int RandomStream::Index(int n) {
  CHECK_GT(n, 0);
  const uint64_t range = static_cast<uint64_t>(n);
  const uint64_t limit = UINT64_MAX - UINT64_MAX % range;
  uint64_t x;
  do {
    x = NextU64();
  } while (x >= limit);
  return static_cast<int>(x % range);
}

}  // namespace ssli::tools
