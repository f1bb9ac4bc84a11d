#include "solver/gradient_sum.h"

#include <algorithm>

#include "nets/ssli_net.h"

namespace ssli::solver {

std::vector<float> PackPretextBlocks(const std::vector<nets::ParameterBlock>& blocks,
                                     const float* pretext) {
  const nets::BlockMask reached = nets::SsliNet::PretextGradientMask();
  std::vector<float> packed;
  for (size_t b = 0; b < blocks.size(); ++b) {
    if (!reached.Allows(static_cast<int>(b))) continue;
    const float* slice = pretext + blocks[b].offset;
    packed.insert(packed.end(), slice, slice + blocks[b].size);
  }
  return packed;
}

void UnpackPretextBlocks(const std::vector<nets::ParameterBlock>& blocks, const float* packed,
                         float* pretext) {
  const nets::BlockMask reached = nets::SsliNet::PretextGradientMask();
  for (size_t b = 0; b < blocks.size(); ++b) {
    if (!reached.Allows(static_cast<int>(b))) continue;
    std::copy(packed, packed + blocks[b].size, pretext + blocks[b].offset);
    packed += blocks[b].size;
  }
}

bool SumGradientAndPretext(RankGroup* ranks, const std::vector<nets::ParameterBlock>& blocks,
                           float* gradient, int64_t n, std::vector<float>* pretext,
                           std::string* error) {
  std::vector<float> packed(gradient, gradient + n);
  const std::vector<float> part = PackPretextBlocks(blocks, pretext->data());
  packed.insert(packed.end(), part.begin(), part.end());
  if (!ranks->SumInRankOrder(packed.data(), static_cast<int64_t>(packed.size()), error))
    return false;
  std::copy(packed.begin(), packed.begin() + n, gradient);
  std::fill(pretext->begin(), pretext->end(), 0.0f);  // the rank-order sum of zeros
  UnpackPretextBlocks(blocks, packed.data() + n, pretext->data());
  return true;
}

}  // namespace ssli::solver
