#include "nets/pretext_head.h"

#include "nets/ops_basic.h"

namespace ssli::nets {

PretextHead::PretextHead(ParameterLayout* layout, const std::string& name, int feature_width,
                         int hidden, int num_modes, int outputs_per_mode)
    : Layer(layout, name),
      block0_(layout, name + ".0", feature_width + 1, hidden),
      block1_(layout, name + ".1", hidden, hidden),
      out_(layout, name + ".2", hidden, num_modes * outputs_per_mode) {
  Finish(layout);
}

template <typename T>
Var<T> PretextHead::Forward(const Parameters<T>& p, const Var<T>& features, const RowIndex& target,
                            const RowIndex& other, const Var<T>& distance) const {
  CHECK_EQ(target.size, other.size);
  CHECK(distance.rows() == target.size && distance.cols() == 1);
  const Var<T> difference = Sub(GatherRows(features, target), GatherRows(features, other));
  const Var<T> input = ConcatColumns({difference, distance});
  return out_.Forward(p, block1_.Forward(p, block0_.Forward(p, input)));
}

template Var<float> PretextHead::Forward(const Parameters<float>&, const Var<float>&,
                                         const RowIndex&, const RowIndex&, const Var<float>&) const;
template Var<double> PretextHead::Forward(const Parameters<double>&, const Var<double>&,
                                          const RowIndex&, const RowIndex&,
                                          const Var<double>&) const;

}  // namespace ssli::nets
