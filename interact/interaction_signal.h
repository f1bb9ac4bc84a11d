// Is there interaction signal in the data? A statistic of raw scenes that
// needs no network and no map (results/interaction/README.md):
//
//   free flow   the target's constant-velocity forecast from step 19 (the
//               velocity over the last velocity_window_steps observed
//               steps, timestamps as in the file), the simplest predictor
//               that ignores everybody else;
//   departs     its final displacement error (at the target's last valid
//               future step, SPEC §1) exceeds departure_m: the target
//               braked, stopped, accelerated, turned or changed lanes;
//   near        another agent comes within near_m of the target's future
//               path (SPEC §2 step 1: min over valid future steps of both,
//               any pairing -- the curation's candidate test);
//   oracle      the free-flow forecast that is also given the *true*
//               futures of the others: it never passes, along its own
//               direction, a leader (an agent ahead within leader_range_m,
//               laterally within lane_half_width_m, not oncoming) closer
//               than min_gap_m to the leader's true position at that step,
//               and it holds min_gap_m before a conflict point that a
//               crossing agent's true future enters first (the first
//               future step at which that agent is inside the target's
//               lane band ahead, earlier than the free-flow forecast gets
//               there), until that agent has left the band.
// How much the oracle lowers the mean FDE is the part of the target's
// future that the others' behaviour explains for a simple predictor -- an
// upper bound of sorts on what A2A can add to it.
//   hedged      the same two forecasts as six hypotheses, constant
//               accelerations (hedge_accelerations) along the same line, each
//               scored by the best of six (min FDE, as minFDE_6 scores
//               modes): what the others' futures add to a forecaster that
//               already spreads its modes over braking and not braking.
//               Where the oracle's gain is large but the hedged gain small,
//               the others decide *which* mode is right (minFDE_1), not
//               whether one of six is (minFDE_6).
//
//   InteractionSignalAccumulator acc(InteractionSignalOptions{});
//   for (const Scene& scene : scenes) acc.Add(scene);
//   std::cout << acc.Summary().Table();   // .ToJson()
#pragma once

#include <string>
#include <vector>

#include "io/scene.h"

namespace ssli::interact {

struct InteractionSignalOptions {
  int velocity_window_steps = 5;  // v = (p19 - p[19-w]) / elapsed
  double departure_m = 2.0;       // the Argoverse miss threshold
  double near_m = 5.0;            // SPEC §2 d_th
  double leader_range_m = 60.0;
  double lane_half_width_m = 2.0;
  double min_gap_m = 6.0;  // bumper-to-bumper plus standstill, centre to centre
  // m/s^2; speed held at 0 once reached. From hard braking to mild acceleration.
  std::vector<double> hedge_accelerations = {-4.0, -2.0, -1.0, 0.0, 0.5, 1.5};

  bool IsValid(std::string* error) const;
};

// One target's numbers; valid = false if the target lacks the velocity
// window or any valid future step (then the rest is unset).
struct TargetSignal {
  bool valid = false;
  double free_flow_fde = 0;
  double oracle_fde = 0;
  bool departs = false;
  bool near = false;
  bool has_leader = false;
  bool has_crossing = false;        // a crossing agent holds the target at some step
  double hedged_free_flow_fde = 0;  // best of the hedge hypotheses, free
  double hedged_oracle_fde = 0;     // best of the hedge hypotheses, each held by the oracle
};

TargetSignal MeasureTargetSignal(const io::Scene& scene, const InteractionSignalOptions& options);

struct InteractionSignalSummary {
  int scenes = 0, measured = 0;
  int departs = 0, near = 0, departs_and_near = 0;
  int with_leader = 0, with_crossing = 0, oracle_applies = 0;  // leader or crossing
  double free_flow_fde = 0, oracle_fde = 0;                    // means over measured
  double applies_free_flow_fde = 0, applies_oracle_fde = 0;    // means where the oracle applies
  double hedged_free_flow_fde = 0, hedged_oracle_fde = 0;      // means over measured
  double oracle_gain() const;          // 1 - oracle / free flow, all measured
  double applies_oracle_gain() const;  // the same where it applies
  double hedged_oracle_gain() const;   // 1 - hedged oracle / hedged free flow

  std::string ToJson() const;
  std::string Table() const;
};

class InteractionSignalAccumulator {
 public:
  explicit InteractionSignalAccumulator(const InteractionSignalOptions& options);
  void Add(const io::Scene& scene);
  InteractionSignalSummary Summary() const;

 private:
  InteractionSignalOptions options_;
  InteractionSignalSummary sums_;
};

// The statistic over Argoverse-format CSV scene files (`ssli signal`).
// Unreadable files are skipped: counted in *skipped, their messages (the
// first `max_messages`) appended to *messages.
InteractionSignalSummary MeasureInteractionSignal(const std::vector<std::string>& files,
                                                  const InteractionSignalOptions& options,
                                                  int* skipped, std::vector<std::string>* messages,
                                                  int max_messages = 5);

}  // namespace ssli::interact
