// The bfloat16 rounding of one float, shared by the kernels that round
// (bfloat16.cc, sequence.cc). Internal to the ISA kernels.
#pragma once

#include <cstdint>
#include <cstring>

namespace ssli::nets::kernels::internal {

// The upper 16 bits of x rounded to nearest, ties to even; a NaN keeps a
// set mantissa bit (quiet), so it never rounds to infinity.
inline uint16_t Bfloat16Bits(float x) {
  uint32_t u;
  std::memcpy(&u, &x, sizeof(u));
  const bool nan = (u & 0x7fffffffu) > 0x7f800000u;
  const uint32_t rounded = (u + 0x7fffu + ((u >> 16) & 1u)) >> 16;
  return static_cast<uint16_t>(nan ? (u >> 16) | 0x40u : rounded);
}

}  // namespace ssli::nets::kernels::internal
