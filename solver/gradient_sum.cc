#include "solver/gradient_sum.h"

#include <algorithm>

#include "nets/ssli_net.h"

namespace ssli::solver {

bool SumGradientAndPretext(RankGroup* ranks, const std::vector<nets::ParameterBlock>& blocks,
                           float* gradient, int64_t n, std::vector<float>* pretext,
                           std::string* error) {
  const nets::BlockMask reached = nets::SsliNet::PretextGradientMask();
  std::vector<float> packed(gradient, gradient + n);
  for (size_t b = 0; b < blocks.size(); ++b) {
    if (!reached.Allows(static_cast<int>(b))) continue;
    const float* slice = pretext->data() + blocks[b].offset;
    packed.insert(packed.end(), slice, slice + blocks[b].size);
  }
  if (!ranks->SumInRankOrder(packed.data(), static_cast<int64_t>(packed.size()), error))
    return false;
  std::copy(packed.begin(), packed.begin() + n, gradient);
  const float* next = packed.data() + n;
  for (size_t b = 0; b < blocks.size(); ++b) {
    float* slice = pretext->data() + blocks[b].offset;
    if (reached.Allows(static_cast<int>(b))) {
      std::copy(next, next + blocks[b].size, slice);
      next += blocks[b].size;
    } else {
      std::fill(slice, slice + blocks[b].size, 0.0f);  // the rank-order sum of zeros
    }
  }
  return true;
}

}  // namespace ssli::solver
