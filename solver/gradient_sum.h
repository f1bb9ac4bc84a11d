// The across-ranks sum of a step's gradient together with its pretext-only
// part (for the per-block pretext norms, net_objective.h), in one
// collective.
//
//   if (!SumGradientAndPretext(ranks, net.layout().blocks(), g, n, &pretext, &error)) ...
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "nets/parameters.h"
#include "solver/rank_group.h"

namespace ssli::solver {

// Sums the ranks' gradient[0, n) and pretext[0, n) (RankGroup::
// SumInRankOrder). The pretext sweep reaches only the blocks of
// SsliNet::PretextGradientMask() (A2A, the pretext heads, the task
// weights), so *pretext is zero elsewhere on every rank and only those
// blocks travel, packed behind the gradient: n + m floats in one call
// instead of 2n in two. The sum is element by element in rank order
// whatever the packing, so the result is bit-identical to two sums.
// The blocks of SsliNet::PretextGradientMask() of pretext[0, n), one after
// the other (what travels of the pretext gradient), and back: the packed
// values into their blocks of pretext, which is left untouched elsewhere.
std::vector<float> PackPretextBlocks(const std::vector<nets::ParameterBlock>& blocks,
                                     const float* pretext);
void UnpackPretextBlocks(const std::vector<nets::ParameterBlock>& blocks, const float* packed,
                         float* pretext);

bool SumGradientAndPretext(RankGroup* ranks, const std::vector<nets::ParameterBlock>& blocks,
                           float* gradient, int64_t n, std::vector<float>* pretext,
                           std::string* error);

}  // namespace ssli::solver
