// The best mode k* of each actor (SPEC §6, LaneGCN PredLoss): the mode whose
// position at the actor's last valid future step is nearest the ground
// truth there (the lowest k wins an exact tie, like torch.min). k* selects
// the regressed mode of the main loss, anchors the max-margin confidence
// loss and, for a target T, chooses which of the K pretext outputs of T's
// pairs is scored.
//
// Decided on the value part of the predictions (scalar_part.h), so float,
// double and Jet evaluations agree; the errors are computed in double.
//
//   std::vector<BestMode> best = FindBestModes(truth, /*num_modes=*/6, out.reg.value());
//   int k_star = best[target_row].mode;   // -1: the actor has no valid future
#pragma once

#include <cmath>
#include <vector>

#include <glog/logging.h>

#include "losses/future_truth.h"
#include "losses/scalar_part.h"

namespace ssli::losses {

// The layout of the header's regression output (nets/header.h): actor i,
// mode k, step t (0-based) at reg[i * K*T*2 + 2 * (k*T + t) + {0: x, 1: y}].
inline int64_t RegIndex(int actor, int mode, int step, int num_modes, int num_steps) {
  return (static_cast<int64_t>(actor) * num_modes * num_steps +
          static_cast<int64_t>(mode) * num_steps + step) *
         2;
}

struct BestMode {
  int mode = -1;              // k*, or -1 when the actor has no valid future step
  int last_step = -1;         // the step the endpoint errors are taken at
  double endpoint_error = 0;  // ||reg(k*, last_step) - truth(last_step)||, metres
};

// errors[k] = ||reg(actor, k, step) - truth(actor, step)|| for k < num_modes.
template <typename T>
void EndpointErrors(const FutureTruth& truth, int num_modes, const T* reg, int actor, int step,
                    double* errors) {
  const double gx = truth.x(actor, step), gy = truth.y(actor, step);
  for (int k = 0; k < num_modes; ++k) {
    const int64_t o = RegIndex(actor, k, step, num_modes, truth.num_steps());
    const double dx = ScalarPart(reg[o]) - gx, dy = ScalarPart(reg[o + 1]) - gy;
    errors[k] = std::sqrt(dx * dx + dy * dy);
  }
}

// reg: (truth.num_actors(), num_modes * truth.num_steps() * 2), see RegIndex.
template <typename T>
std::vector<BestMode> FindBestModes(const FutureTruth& truth, int num_modes, const T* reg) {
  CHECK_GE(num_modes, 1);
  std::vector<BestMode> best(truth.num_actors());
  std::vector<double> errors(num_modes);
  for (int i = 0; i < truth.num_actors(); ++i) {
    const int last = truth.last_valid_step(i);
    if (last < 0) continue;
    EndpointErrors(truth, num_modes, reg, i, last, errors.data());
    BestMode& b = best[i];
    b.last_step = last;
    b.mode = 0;
    for (int k = 1; k < num_modes; ++k) {
      if (errors[k] < errors[b.mode]) b.mode = k;
    }
    b.endpoint_error = errors[b.mode];
  }
  return best;
}

}  // namespace ssli::losses
