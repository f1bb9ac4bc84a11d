// A pretext head f_RG / f_CD / f_DM / f_TI (SPEC §5): for each pair (target T,
// interacting agent j) the input [v_T - v_j, d0_Tj] (v = A2A output
// features, d0 = their distance at step 19, 129 values), two residual blocks
// of 128, then K outputs of 1 / 4 / 3 / 5 values (one per mode).
//
//   PretextHead head(&layout, "pretext_rg", 128, 128, 6, 1);
//   Var<float> out = head.Forward(params, features, targets, others, d0);  // (P, 6)
#pragma once

#include <string>

#include "nets/basic_layers.h"
#include "nets/ops_rows.h"

namespace ssli::nets {

class PretextHead : public Layer {
 public:
  PretextHead(ParameterLayout* layout, const std::string& name, int feature_width, int hidden,
              int num_modes, int outputs_per_mode);
  // features (N, feature_width); target / other: (P) rows of features;
  // distance (P, 1) constant. -> (P, K * outputs): mode k at columns
  // [k * outputs, (k+1) * outputs).
  template <typename T>
  Var<T> Forward(const Parameters<T>& p, const Var<T>& features, const RowIndex& target,
                 const RowIndex& other, const Var<T>& distance) const;

 private:
  LinearRes block0_, block1_;
  LinearLayer out_;
};

}  // namespace ssli::nets
