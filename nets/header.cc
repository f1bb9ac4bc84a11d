#include "nets/header.h"

#include <vector>

#include "nets/ops_basic.h"
#include "nets/ops_linear.h"
#include "nets/ops_norm.h"
#include "nets/ops_rows.h"
#include "nets/precision.h"

namespace ssli::nets {

Header::Header(ParameterLayout* layout, const std::string& name, const NetConfig& config)
    : Layer(layout, name),
      width_(config.actor_width),
      modes_(config.num_modes),
      steps_(config.future_steps),
      dest_dist0_(layout, name + ".att_dest.dist.0", 2, config.actor_width),
      dest_dist2_(layout, name + ".att_dest.dist.2", config.actor_width, config.actor_width,
                  /*relu=*/true),
      dest_agt_(layout, name + ".att_dest.agt", 2 * config.actor_width, config.actor_width,
                /*relu=*/true),
      cls0_(layout, name + ".cls.0", config.actor_width, config.actor_width),
      cls1_(layout, name + ".cls.1", config.actor_width, 1) {
  const int n = width_, k = modes_;
  const std::string pred = name + ".pred.{k}";
  linear1_ = layout->Add(pred + ".0.linear1.weight", k * n, n, Init::kKaimingUniform, n);
  norm1_gamma_ = layout->Add(pred + ".0.norm1.weight", 1, k * n, Init::kOnes);
  norm1_beta_ = layout->Add(pred + ".0.norm1.bias", 1, k * n, Init::kZeros);
  linear2_ = layout->Add(pred + ".0.linear2.weight", k * n, n, Init::kKaimingUniform, n);
  norm2_gamma_ = layout->Add(pred + ".0.norm2.weight", 1, k * n, Init::kOnes);
  norm2_beta_ = layout->Add(pred + ".0.norm2.bias", 1, k * n, Init::kZeros);
  out_weight_ = layout->Add(pred + ".1.weight", k * 2 * steps_, n, Init::kKaimingUniform, n);
  out_bias_ = layout->Add(pred + ".1.bias", 1, k * 2 * steps_, Init::kFanInUniform, n);
  Finish(layout);
}

template <typename T>
HeaderOutputs<T> Header::Forward(const Parameters<T>& p, const Var<T>& actors,
                                 const Var<T>& actor_ctrs, const Var<T>& endpoints) const {
  CHECK_EQ(actors.cols(), width_);
  CHECK(actor_ctrs.rows() == actors.rows() && actor_ctrs.cols() == 2);
  Tape<T>* tape = actors.tape();
  // Every product of the header runs in float32 under any precision
  // (nets/precision.h), forward and backward.
  const PrecisionScope float32(Precision::kFloat32);
  const int n = actors.rows(), k = modes_, out = 2 * steps_;
  GroupNormOptions grouped;
  grouped.groups = k;
  grouped.relu = true;

  // K LinearRes branches side by side, then K Linear(128, 60) heads.
  SumTerms<T> first;
  first.Linear(actors, p.OnTape(tape, linear1_));
  const Var<T> h1 =
      NormalizedSum(first, p.OnTape(tape, norm1_gamma_), p.OnTape(tape, norm1_beta_), grouped);
  std::vector<Var<T>> copies(k, actors);
  const Var<T> tiled = ConcatColumns(std::span<const Var<T>>(copies));
  const Var<T> h2 =
      GroupNorm(GroupedLinear(h1, p.OnTape(tape, linear2_), Var<T>(), k),
                p.OnTape(tape, norm2_gamma_), p.OnTape(tape, norm2_beta_), grouped, tiled);
  const Var<T> offsets =
      GroupedLinear(h2, p.OnTape(tape, out_weight_), p.OnTape(tape, out_bias_), k);
  Var<T> centres = tape->Constant(n, k * out);
  for (int r = 0; r < n; ++r) {
    for (int j = 0; j < k * out; ++j) {
      centres.mutable_value()[static_cast<int64_t>(r) * k * out + j] = actor_ctrs.value(r, j % 2);
    }
  }
  HeaderOutputs<T> result;
  result.reg = Add(offsets, centres);

  // Confidence: AttDest on (actor centre - mode endpoint), endpoint detached.
  if (endpoints.valid()) CHECK(endpoints.rows() == n * k && endpoints.cols() == 2);
  Var<T> dist = tape->Constant(n * k, 2);
  std::vector<int32_t> actor_of_row(static_cast<size_t>(n) * k);
  for (int r = 0; r < n; ++r) {
    for (int m = 0; m < k; ++m) {
      const int row = r * k + m;
      actor_of_row[row] = r;
      for (int c = 0; c < 2; ++c) {
        const T endpoint = endpoints.valid() ? endpoints.value(row, c)
                                             : result.reg.value(r, m * out + out - 2 + c);
        dist.mutable_value()[2 * row + c] = actor_ctrs.value(r, c) - endpoint;
      }
    }
  }
  const Var<T> d = dest_dist2_.Forward(p, dest_dist0_.ForwardRelu(p, dist));
  const Var<T> w_agt = p.OnTape(tape, dest_agt_.weight());  // n x 2n: [dist | actor]
  const Var<T> actor_part = Linear(actors, w_agt, Var<T>(), width_);
  SumTerms<T> terms;
  terms.Linear(d, w_agt, 0).Gather(actor_part, MakeRowIndex(tape, actor_of_row, n));
  const Var<T> feats = dest_agt_.ForwardTerms(p, terms);
  result.cls = cls1_.Forward(p, cls0_.Forward(p, feats)).Reshape(n, k);
  return result;
}

template HeaderOutputs<float> Header::Forward(const Parameters<float>&, const Var<float>&,
                                              const Var<float>&, const Var<float>&) const;
template HeaderOutputs<double> Header::Forward(const Parameters<double>&, const Var<double>&,
                                               const Var<double>&, const Var<double>&) const;

}  // namespace ssli::nets
