// The range of coordinates accepted from input files (scenes, maps,
// predictions), in metres.
//
// City frames span kilometres (SPEC §1). Far beyond that the float tensors
// lose metre precision and squared distances approach float range (a finite
// 1e39 in double becomes inf in float), so readers reject such values per
// file, at read time, stating this range.
#pragma once

namespace ssli::io {

inline constexpr double kMaxAbsCoordinate = 1e7;

}  // namespace ssli::io
