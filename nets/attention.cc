#include "nets/attention.h"

#include <cmath>
#include <vector>

#include "nets/ops_basic.h"
#include "nets/ops_linear.h"
#include "nets/ops_norm.h"

namespace ssli::nets {

template <typename T>
AttentionPairs<T> BuildAttentionPairs(Tape<T>* tape, const io::MatrixXfR& agent_ctrs,
                                      std::span<const int> agent_offsets,
                                      const io::MatrixXfR& context_ctrs,
                                      std::span<const int> context_offsets, double max_distance) {
  CHECK_EQ(agent_offsets.size(), context_offsets.size()) << "scene counts differ";
  CHECK(!agent_offsets.empty());
  CHECK_EQ(agent_offsets.back(), agent_ctrs.rows());
  CHECK_EQ(context_offsets.back(), context_ctrs.rows());
  std::vector<int32_t> agent, context;
  std::vector<T> offsets;
  const double max_sq = max_distance * max_distance;
  for (size_t s = 0; s + 1 < agent_offsets.size(); ++s) {
    for (int a = agent_offsets[s]; a < agent_offsets[s + 1]; ++a) {
      for (int x = context_offsets[s]; x < context_offsets[s + 1]; ++x) {
        const double dx = static_cast<double>(agent_ctrs(a, 0)) - context_ctrs(x, 0);
        const double dy = static_cast<double>(agent_ctrs(a, 1)) - context_ctrs(x, 1);
        if (dx * dx + dy * dy > max_sq) continue;
        agent.push_back(a);
        context.push_back(x);
        offsets.push_back(static_cast<T>(agent_ctrs(a, 0)) - static_cast<T>(context_ctrs(x, 0)));
        offsets.push_back(static_cast<T>(agent_ctrs(a, 1)) - static_cast<T>(context_ctrs(x, 1)));
      }
    }
  }
  const int num_context = static_cast<int>(context_ctrs.rows());
  std::vector<bool> is_used(num_context, false);
  for (int32_t x : context) is_used[x] = true;
  std::vector<int32_t> used_position(num_context, -1), used;
  for (int x = 0; x < num_context; ++x) {
    if (!is_used[x]) continue;
    used_position[x] = static_cast<int32_t>(used.size());
    used.push_back(x);
  }
  std::vector<int32_t> pair_to_used(context.size());
  for (size_t i = 0; i < context.size(); ++i) pair_to_used[i] = used_position[context[i]];

  AttentionPairs<T> pairs;
  pairs.size = static_cast<int64_t>(agent.size());
  pairs.agent = MakeRowIndex(tape, agent, static_cast<int>(agent_ctrs.rows()));
  pairs.context = MakeRowIndex(tape, context, num_context);
  pairs.used_context = MakeRowIndex(tape, used, num_context);
  pairs.pair_to_used = MakeRowIndex(tape, pair_to_used, static_cast<int>(used.size()));
  pairs.offsets = tape->Constant(static_cast<int>(pairs.size), 2, offsets.data());
  return pairs;
}

Attention::Attention(ParameterLayout* layout, const std::string& name, int agent_width,
                     int context_width, bool zero_init_residual)
    : Layer(layout, name),
      agent_width_(agent_width),
      context_width_(context_width),
      dist0_(layout, name + ".dist.0", 2, context_width),
      dist2_(layout, name + ".dist.2", context_width, context_width, /*relu=*/true),
      query_(layout, name + ".query", agent_width, context_width, /*relu=*/true),
      ctx0_(layout, name + ".ctx.0", 3 * context_width, agent_width, /*relu=*/true),
      ctx1_(layout, name + ".ctx.1", agent_width, agent_width, /*bias=*/false),
      agt_(layout, name + ".agt", agent_width, agent_width, /*bias=*/false),
      norm_gamma_(layout->Add(name + ".norm.weight", 1, agent_width, Init::kOnes)),
      norm_beta_(layout->Add(name + ".norm.bias", 1, agent_width, Init::kZeros)),
      // LaneGCN's `linear` has act=False; its ReLU comes after the residual,
      // which the fused GroupNorm applies in that order.
      linear_(layout, name + ".linear", agent_width, agent_width, /*relu=*/true,
              zero_init_residual ? Init::kZeros : Init::kOnes) {
  Finish(layout);
}

template <typename T>
Var<T> Attention::Forward(const Parameters<T>& p, const Var<T>& agents, const Var<T>& context,
                          const AttentionPairs<T>& pairs) const {
  CHECK_EQ(agents.cols(), agent_width_) << name();
  CHECK_EQ(context.cols(), context_width_) << name();
  CHECK_EQ(pairs.agent.num_rows, agents.rows()) << name() << ": pairs for another agent set";
  CHECK_EQ(pairs.context.num_rows, context.rows()) << name() << ": pairs for another context";
  Tape<T>* tape = agents.tape();
  const Var<T> wc = p.OnTape(tape, ctx0_.weight());  // agent_width x 3 context_width
  const int n = context_width_;

  const Var<T> d = dist2_.Forward(p, dist0_.ForwardRelu(p, pairs.offsets));
  const Var<T> q = query_.Forward(p, agents);
  SumTerms<T> message_terms;
  message_terms.Linear(d, wc, 0);
  const Var<T> query_part = Linear(q, wc, Var<T>(), n);
  message_terms.Gather(query_part, pairs.agent);
  // Context projection on the used context rows only, or on all of them when
  // (nearly) all are used.
  Var<T> context_part;
  if (pairs.used_context.size * 4 < context.rows() * 3) {
    context_part = Linear(GatherRows(context, pairs.used_context), wc, Var<T>(), 2 * n);
    message_terms.Gather(context_part, pairs.pair_to_used);
  } else {
    context_part = Linear(context, wc, Var<T>(), 2 * n);
    message_terms.Gather(context_part, pairs.context);
  }
  const Var<T> message = ctx0_.ForwardTerms(p, message_terms);
  const Var<T> summed = ScatterAddRows(message, pairs.agent);
  SumTerms<T> mixed;
  mixed.Linear(agents, p.OnTape(tape, agt_.weight()))
      .Linear(summed, p.OnTape(tape, ctx1_.weight()));
  GroupNormOptions relu;
  relu.relu = true;
  const Var<T> normed =
      NormalizedSum(mixed, p.OnTape(tape, norm_gamma_), p.OnTape(tape, norm_beta_), relu);
  return linear_.Forward(p, normed, agents);
}

#define SSLI_INSTANTIATE_ATTENTION(T)                                                        \
  template AttentionPairs<T> BuildAttentionPairs(Tape<T>*, const io::MatrixXfR&,             \
                                                 std::span<const int>, const io::MatrixXfR&, \
                                                 std::span<const int>, double);              \
  template Var<T> Attention::Forward(const Parameters<T>&, const Var<T>&, const Var<T>&,     \
                                     const AttentionPairs<T>&) const;

SSLI_INSTANTIATE_ATTENTION(float)
SSLI_INSTANTIATE_ATTENTION(double)

}  // namespace ssli::nets
