// The arithmetic of GraphConv (ops_graph.h) on raw arrays, shared by the
// GraphConv op and the fused NormalizedSum (ops_fused.h). Internal to nets/.
#pragma once

#include <cstdint>

#include "nets/ops_graph.h"

namespace ssli::nets::internal {

// y (M_out x out) (+)= GraphConv(x (M x in), w (out x (R+1)*in)), M_out = num_targets.
template <typename T>
void GraphConvForward(Tape<T>* tape, const T* x, int64_t in, const T* w, int64_t out,
                      const GraphRelations& relations, T* y, bool accumulate);

// From dy (M_out x out): dx (M x in) (+)= d/dx (if dx is not null) and dw += d/dw (if dw
// is not null). Uses tape scratch slots 0..2.
template <typename T>
void GraphConvBackward(Tape<T>* tape, const T* dy, const T* x, int64_t in, const T* w, int64_t out,
                       const GraphRelations& relations, T* dx, bool accumulate_dx, T* dw);

}  // namespace ssli::nets::internal
