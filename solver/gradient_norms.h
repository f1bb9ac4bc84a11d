// Euclidean norms of slices of a flat gradient (accumulated in double) and
// the check that an objective's parameter blocks fit its parameter vector.
//
//   double norm = GradientNorm(gradient, block.offset, block.size);
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "solver/training_objective.h"

namespace ssli::solver {

// ||gradient[offset, offset + size)||.
double GradientNorm(const float* gradient, int64_t offset, int64_t size);

// The squared norm of gradient[0, num_parameters) -- finite iff every entry
// is (a float squared cannot overflow a double) -- and each block's norm in
// *block_norms. One pass when the blocks tile the vector in order.
double SquaredNormAndBlockNorms(const float* gradient, int64_t num_parameters,
                                const std::vector<ParameterBlockRange>& blocks,
                                std::vector<double>* block_norms);

// CHECKs (a programmer error in the objective) that every block lies in
// [0, num_parameters) with size >= 0 and has a non-empty, unique name.
void CheckParameterBlocks(const std::vector<ParameterBlockRange>& blocks, int64_t num_parameters);

// "name:size,name:size,...|total": a description of a parameter layout, to
// fold into an architecture fingerprint (checkpoint.h).
std::string ParameterBlocksFingerprint(const std::vector<ParameterBlockRange>& blocks,
                                       int64_t num_parameters);

}  // namespace ssli::solver
