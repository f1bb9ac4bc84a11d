// LaneGCN's prediction header PredNet (SPEC §5): K = 6 trajectory modes, each
// a LinearRes + Linear regressing 30 future (x, y) offsets from the actor's
// centre, and a confidence branch conditioned on each mode's endpoint
// (AttDest: an MLP on the offset from the endpoint to the actor, fused with
// the actor feature, then LinearRes + Linear to one score).
//
// The K mode branches run as grouped ops (GroupedLinear, GroupNorm with K
// column groups) over an (N, K*128) matrix instead of K separate layers; the
// stored tensors are stacked over modes: "header.pred.{k}.0.linear1.weight"
// is (K*128, 128) with mode k in rows [128k, 128(k+1)); the norm vectors are
// (1, K*128) with mode k in columns [128k, 128(k+1)).
//
// Modes are returned in their natural (branch) order, not sorted by score as
// LaneGCN's PredNet does: the losses and metrics pick or sort modes
// themselves, and mode k of the pretext heads is tied to branch k. The
// endpoint fed to the confidence branch is a constant (LaneGCN's detach).
// All its products (the K regressions and the confidence branch) run in
// float32 under --precision=bf16, forward and backward (nets/precision.h
// says why).
//
//   Header header(&layout, "header", config);
//   HeaderOutputs<float> out = header.Forward(params, actors, actor_ctrs);
#pragma once

#include <string>

#include "nets/basic_layers.h"
#include "nets/net_config.h"

namespace ssli::nets {

template <typename T>
struct HeaderOutputs {
  // (N, K*T*2): mode k, future step t (0-based) at columns 2(k*T + t) + {0: x, 1: y},
  // positions in the target frame (offsets plus the actor's step-19 centre).
  Var<T> reg;
  Var<T> cls;  // (N, K) confidence scores
};

class Header : public Layer {
 public:
  Header(ParameterLayout* layout, const std::string& name, const NetConfig& config);
  // actors (N, actor_width); actor_ctrs (N, 2) constant step-19 centres.
  // endpoints: (N*K, 2) mode endpoints the confidence branch conditions on
  // (row n*K + k); invalid = the regressed ones, detached (LaneGCN). Passing
  // fixed endpoints makes the outputs a plain function of the inputs, for
  // finite-difference checks.
  template <typename T>
  HeaderOutputs<T> Forward(const Parameters<T>& p, const Var<T>& actors, const Var<T>& actor_ctrs,
                           const Var<T>& endpoints = Var<T>()) const;

 private:
  int width_, modes_, steps_;
  ParameterId linear1_, norm1_gamma_, norm1_beta_, linear2_, norm2_gamma_, norm2_beta_;
  ParameterId out_weight_, out_bias_;
  LinearLayer dest_dist0_;
  LinearGn dest_dist2_, dest_agt_;
  LinearRes cls0_;
  LinearLayer cls1_;
};

}  // namespace ssli::nets
