// LaneGCN's basic layers (lanegcn layers.py), on the tape:
//
//   LinearLayer  nn.Linear(in, out) with bias
//   LinearGn     LaneGCN `Linear`: nn.Linear without bias, GroupNorm(1), optional ReLU
//   LinearRes    LaneGCN `LinearRes`: two LinearGn with a (projected) residual, ReLU
//   Conv1dGn     LaneGCN `Conv1d`: Conv1d(k=3, no bias), GroupNorm(1) over C x L, optional ReLU
//   Res1d        LaneGCN `Res1d`: two Conv1dGn with a (1x1, strided) residual, ReLU
//
// GroupNorm(1 group) is a LayerNorm over the channels (SPEC §5). Conv1d inputs
// use the time-major layout of ops_sequence.h: (N*steps, C).
//
//   LinearRes block(&layout, "header.cls.0", 128, 128);
//   Var<float> y = block.Forward(params, x);       // x (R, 128) -> (R, 128)
//   Res1d res(&layout, "actor_net.groups.1.0", 32, 64, /*stride=*/2);
//   Var<float> z = res.Forward(params, h, /*steps=*/20);  // (N*20, 32) -> (N*10, 64)
#pragma once

#include <optional>
#include <string>

#include "nets/layer.h"
#include "nets/ops_fused.h"

namespace ssli::nets {

class LinearLayer : public Layer {
 public:
  LinearLayer(ParameterLayout* layout, const std::string& name, int in, int out, bool bias = true);
  template <typename T>
  Var<T> Forward(const Parameters<T>& p, const Var<T>& x) const;
  // relu(x W^T + b), fused (needs the bias).
  template <typename T>
  Var<T> ForwardRelu(const Parameters<T>& p, const Var<T>& x) const;
  ParameterId weight() const { return weight_; }
  ParameterId bias() const { return bias_; }

 private:
  ParameterId weight_, bias_;
};

class LinearGn : public Layer {
 public:
  // Tensors "<name>.linear.weight", "<name>.norm.weight", "<name>.norm.bias".
  // `gamma_init` kZeros makes act(GN(x W^T) + residual) start as act(residual):
  // a residual branch that starts switched off (docs/design.md §5).
  LinearGn(ParameterLayout* layout, const std::string& name, int in, int out, bool relu = true,
           Init gamma_init = Init::kOnes);
  // Tensors "<linear>.weight", "<norm>.weight", "<norm>.bias" (LaneGCN's LinearRes naming).
  LinearGn(ParameterLayout* layout, const std::string& linear, const std::string& norm, int in,
           int out, bool relu, Init gamma_init = Init::kOnes);
  // act(GN(x W^T) + residual), one fused op (ops_fused.h).
  template <typename T>
  Var<T> Forward(const Parameters<T>& p, const Var<T>& x, const Var<T>& residual = Var<T>()) const;
  // act(GN(sum of terms) + residual) for callers that build the product from
  // pieces (a concatenated input through windows of weight(), gathered rows).
  template <typename T>
  Var<T> ForwardTerms(const Parameters<T>& p, const SumTerms<T>& terms,
                      const Var<T>& residual = Var<T>()) const;
  ParameterId weight() const { return weight_; }

 private:
  ParameterId weight_, gamma_, beta_;
  bool relu_;
};

class LinearRes : public Layer {
 public:
  LinearRes(ParameterLayout* layout, const std::string& name, int in, int out);
  template <typename T>
  Var<T> Forward(const Parameters<T>& p, const Var<T>& x) const;

 private:
  LinearGn first_, second_;
  std::optional<LinearGn> transform_;  // when in != out
};

class Conv1dGn : public Layer {
 public:
  // Tensors "<conv>.weight" (out x in*kernel: PyTorch's (out, in, kernel)),
  // "<norm>.weight", "<norm>.bias". Padding is (kernel - 1) / 2.
  Conv1dGn(ParameterLayout* layout, const std::string& conv, const std::string& norm, int in,
           int out, bool relu, int kernel = 3, int stride = 1);
  // x (N*steps, in) -> (N*out_steps, out).
  template <typename T>
  Var<T> Forward(const Parameters<T>& p, const Var<T>& x, int steps,
                 const Var<T>& residual = Var<T>()) const;
  int OutputSteps(int steps) const;

 private:
  ParameterId weight_, gamma_, beta_;
  int in_, kernel_, stride_;
  bool relu_;
};

class Res1d : public Layer {
 public:
  Res1d(ParameterLayout* layout, const std::string& name, int in, int out, int stride = 1);
  // x (N*steps, in) -> (N*out_steps, out), out_steps = OutputSteps(steps).
  template <typename T>
  Var<T> Forward(const Parameters<T>& p, const Var<T>& x, int steps) const;
  int OutputSteps(int steps) const { return conv1_.OutputSteps(steps); }

 private:
  Conv1dGn conv1_, conv2_;
  std::optional<Conv1dGn> downsample_;  // 1x1, strided, when stride != 1 or in != out
};

}  // namespace ssli::nets
