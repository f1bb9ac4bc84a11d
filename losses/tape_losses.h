// The six cost terms of SPEC §6 recorded on the nets/ tape, for training:
// the same values as the cost functors of this folder (which are their
// reference: the tests compare these tapes' reverse-mode gradients with the
// functors' ceres::Jet gradients), built from a handful of tape ops
// (nets/ops_loss.h) so that one backward sweep per loss group gives the
// parameter gradients.
//
// Each function takes the arguments of the matching functor's constructor
// plus the network output(s) it reads, takes the functor's discrete
// decisions (best mode k*, active hinge terms, scored pairs) on the output
// values, and returns a 1 x 1 Var on the output's tape. A term without any
// contribution (no valid future, no active hinge, no scored pair) returns a
// 1 x 1 constant 0, which a backward sweep skips.
//
//   Var<float> main = Add(TrajectoryRegressionLoss(out.reg, truth, 6),
//                         ModeConfidenceLoss(out.reg, out.cls, truth, 6));
//   tape.Backward(main);
//   Var<float> rg = RangeGapLoss(out.pretext[0], rg_pairs, 6);
//   tape.Backward(rg, SsliNet::PretextGradientMask(), /*seed=*/lambda_rg);
#pragma once

#include <cstdint>
#include <vector>

#include "losses/future_truth.h"
#include "losses/mode_confidence_cost.h"
#include "losses/pretext_pair.h"
#include "losses/smooth_l1.h"
#include "nets/tape.h"

namespace ssli::losses {

// TrajectoryRegressionCost on the tape. reg: (truth.num_actors(),
// num_modes * truth.num_steps() * 2), layout RegIndex() (best_mode.h).
template <typename T>
nets::Var<T> TrajectoryRegressionLoss(const nets::Var<T>& reg, const FutureTruth& truth,
                                      int num_modes, double beta = kSmoothL1Beta);

// ModeConfidenceCost on the tape. reg as above (only its values are read:
// the cost has no derivative with respect to it); cls: (num_actors, num_modes).
// `active_terms` (optional) receives the number of active hinge terms, the
// cost's normaliser (a batch split in shards renormalises by the total).
template <typename T>
nets::Var<T> ModeConfidenceLoss(const nets::Var<T>& reg, const nets::Var<T>& cls,
                                const FutureTruth& truth, int num_modes,
                                double margin = kConfidenceMargin,
                                double error_threshold = kConfidenceErrorThreshold,
                                double ignore_gap = kConfidenceIgnoreGap,
                                int64_t* active_terms = nullptr);

// RangeGapCost on the tape. rg: (pairs.size(), num_modes).
template <typename T>
nets::Var<T> RangeGapLoss(const nets::Var<T>& rg, const std::vector<RangeGapPair>& pairs,
                          int num_modes, double beta = kSmoothL1Beta);

// The cross-entropy of ClosestDistanceCost, DirectionOfMovementCost and
// InteractionTypeCost on the tape (num_classes = the functor's
// kNumClasses). logits: (pairs.size(), num_modes * num_classes), pair p's
// mode k class c at column k * num_classes + c.
template <typename T>
nets::Var<T> PretextClassLoss(const nets::Var<T>& logits, const std::vector<ClassPair>& pairs,
                              int num_modes, int num_classes);

}  // namespace ssli::losses
