// LaneGCN's attention block `Att` (SPEC §5; used by M2A and A2A): every agent
// aggregates messages from the context nodes of its own scene within a
// distance, computed from the pair's offset, the agent's query and the
// context feature:
//
//   d   = relu(GN(W_d2 relu(W_d0 (c_a - c_x) + b_d0)))      per pair
//   q   = relu(GN(W_q v_a))                                  per agent
//   m   = relu(GN(W_c [d, q_a, f_x]))                        per pair
//   a   = relu(GN(W_agt v_a + sum_{pairs of a} W_c1 m))     per agent
//   out = relu(GN(W_lin a) + v_a)
//
// Evaluated in an algebraically equal but cheaper order than the reference:
// W_c [d, q_a, f_x] = W_c,d d + (W_c,q q)_a + (W_c,x f)_x, so the query and
// context projections run once per agent / per used context node and are
// gathered to the pairs; and the bias-free W_c1 commutes with the sum over
// pairs, so it runs once per agent after the scatter-add. Only two 128-wide
// GEMMs run per pair instead of six.
//
// Pairs are found per scene (SceneBatch offsets) and numbered in the batch's
// rows directly, so a scene without pairs (no lanes, a lone actor) leaves
// every other scene's indices untouched (LaneGCN's reference loop skips the
// count increments for such a scene and shifts all later scenes). An agent
// without pairs still goes through the block (its sum is zero); LaneGCN
// instead skips the norm when the *whole batch* has no context, which would
// make a scene's output depend on its batch mates.
//
//   AttentionPairs<float> pairs = BuildAttentionPairs(&tape, batch.ctrs, batch.actor_offset,
//                                                     batch.graph.ctrs, batch.node_offset, 12.0);
//   Var<float> actors2 = att.Forward(params, actors, nodes, pairs);
#pragma once

#include <optional>
#include <span>
#include <string>

#include "io/scene_tensors.h"
#include "nets/basic_layers.h"
#include "nets/ops_rows.h"

namespace ssli::nets {

template <typename T>
struct AttentionPairs {
  int64_t size = 0;       // P
  RowIndex agent;         // (P) agent row of each pair, ascending; num_rows = agents
  RowIndex context;       // (P) context row of each pair; num_rows = context rows
  RowIndex used_context;  // (U) the distinct context rows in pairs, ascending
  RowIndex pair_to_used;  // (P) position of each pair's context row in used_context
  Var<T> offsets;         // (P x 2) constant: agent centre - context centre
};

// All (agent, context) pairs of the same scene with ||c_a - c_x|| <= max_distance
// (LaneGCN's `dist <= dist_th`); scene s owns rows [offsets[s], offsets[s+1])
// of each side. Both offset lists have S + 1 entries.
template <typename T>
AttentionPairs<T> BuildAttentionPairs(Tape<T>* tape, const io::MatrixXfR& agent_ctrs,
                                      std::span<const int> agent_offsets,
                                      const io::MatrixXfR& context_ctrs,
                                      std::span<const int> context_offsets, double max_distance);

class Attention : public Layer {
 public:
  // `zero_init_residual`: the branch's last GroupNorm scale starts at 0, so
  // the block starts as the identity on its (non-negative) agent features
  // and the branch grows only as far as it helps (docs/design.md §5).
  Attention(ParameterLayout* layout, const std::string& name, int agent_width, int context_width,
            bool zero_init_residual = false);
  // agents (Na x agent_width), context (Nc x context_width) -> (Na x agent_width).
  template <typename T>
  Var<T> Forward(const Parameters<T>& p, const Var<T>& agents, const Var<T>& context,
                 const AttentionPairs<T>& pairs) const;

 private:
  int agent_width_, context_width_;
  LinearLayer dist0_;
  LinearGn dist2_, query_, ctx0_;
  LinearLayer ctx1_, agt_;
  ParameterId norm_gamma_, norm_beta_;
  LinearGn linear_;
};

}  // namespace ssli::nets
