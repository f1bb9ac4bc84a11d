#include "interact/interaction_signal.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/argoverse_csv.h"

namespace ssli::interact {
namespace {

// Below this speed (m/s) the target has no direction: its free-flow
// forecast stands still and the frame's +x is the city's.
constexpr double kStaticSpeed = 0.5;
// An agent moving against the target's direction faster than this (m/s)
// is oncoming and never holds the target.
constexpr double kOncomingSpeed = 1.0;

struct Frame {
  Eigen::Vector2d origin, x_hat, y_hat;
  Eigen::Vector2d To(const Eigen::Vector2d& p) const {
    const Eigen::Vector2d d = p - origin;
    return Eigen::Vector2d(d.dot(x_hat), d.dot(y_hat));
  }
};

// The agent's velocity along the frame's +x at `step`, from its nearest
// earlier valid position (0 if it has none).
double AlongSpeed(const io::Track& track, int step, const io::Scene& scene, const Frame& frame) {
  for (int s = step - 1; s >= 0; --s) {
    if (!track.valid[s]) continue;
    const double dt = scene.timestamps[step] - scene.timestamps[s];
    return (track.xy[step] - track.xy[s]).dot(frame.x_hat) / dt;
  }
  return 0;
}

// Distance along +x covered after `tau` seconds from speed v at constant
// acceleration `accel`, standing still once the speed reaches 0.
double Travelled(double v, double accel, double tau) {
  if (accel < 0 && v + accel * tau <= 0) return v * v / (-2 * accel);
  return v * tau + 0.5 * accel * tau * tau;
}

// One forecast along +x from speed v at acceleration `accel`, free and held:
// the held one never passes, along +x, an agent inside the lane band ahead
// of it closer than min_gap_m at that agent's true position at each step.
struct HeldRun {
  double free_s = 0, held_s = 0;
  bool has_leader = false, has_crossing = false;
};

HeldRun RunHeld(const io::Scene& scene, const Frame& frame, const InteractionSignalOptions& o,
                int now, int last, double v, double accel) {
  HeldRun run;
  double& free_s = run.free_s;
  double& held_s = run.held_s;
  for (int s = now + 1; s <= last; ++s) {
    const double dt = scene.timestamps[s] - scene.timestamps[s - 1];
    // accel = 0 advances by v * dt exactly (the free-flow forecast's bits).
    const double advance =
        accel == 0 ? v * dt
                   : Travelled(v, accel, scene.timestamps[s] - scene.timestamps[now]) -
                         Travelled(v, accel, scene.timestamps[s - 1] - scene.timestamps[now]);
    free_s += advance;
    double bound = held_s + advance;
    int binding = -1;
    for (size_t j = 0; j < scene.tracks.size(); ++j) {
      if (static_cast<int>(j) == scene.target_index) continue;
      const io::Track& other = scene.tracks[j];
      if (!other.valid[s]) continue;
      const Eigen::Vector2d p = frame.To(other.xy[s]);
      if (std::abs(p.y()) >= o.lane_half_width_m || p.x() <= held_s) continue;
      if (AlongSpeed(other, s, scene, frame) < -kOncomingSpeed) continue;
      if (p.x() - o.min_gap_m < bound) {
        bound = p.x() - o.min_gap_m;
        binding = static_cast<int>(j);
      }
    }
    held_s = std::max(held_s, bound);
    if (binding >= 0) {
      const io::Track& other = scene.tracks[binding];
      bool leader = false;
      if (other.valid[now]) {
        const Eigen::Vector2d p = frame.To(other.xy[now]);
        leader = std::abs(p.y()) < o.lane_half_width_m && p.x() > 0 && p.x() <= o.leader_range_m;
      }
      if (leader) {
        run.has_leader = true;
      } else {
        run.has_crossing = true;
      }
    }
  }
  return run;
}

double Ratio(double a, double b) { return b > 0 ? a / b : 0; }

}  // namespace

bool InteractionSignalOptions::IsValid(std::string* error) const {
  if (velocity_window_steps < 1 || velocity_window_steps > io::kArgoverse1Horizon.now_step()) {
    *error = "velocity_window_steps must be in [1, 19]";
    return false;
  }
  if (!(departure_m > 0 && near_m > 0 && leader_range_m > 0 && lane_half_width_m > 0 &&
        min_gap_m >= 0)) {
    *error = "distances must be positive (min_gap_m >= 0)";
    return false;
  }
  if (hedge_accelerations.empty() ||
      !std::all_of(hedge_accelerations.begin(), hedge_accelerations.end(),
                   [](double a) { return std::isfinite(a); })) {
    *error = "hedge_accelerations must be one or more finite values";
    return false;
  }
  return true;
}

TargetSignal MeasureTargetSignal(const io::Scene& scene, const InteractionSignalOptions& o) {
  TargetSignal result;
  const io::Track& target = scene.target();
  const int now = scene.horizon.now_step(), steps = scene.horizon.total_steps();
  const int window_start = now - o.velocity_window_steps;
  if (!target.valid[now] || !target.valid[window_start]) return result;
  int last = -1;
  for (int s = now + 1; s < steps; ++s) {
    if (target.valid[s]) last = s;
  }
  if (last < 0) return result;
  result.valid = true;

  const Eigen::Vector2d displacement = target.xy[now] - target.xy[window_start];
  const double speed =
      displacement.norm() / (scene.timestamps[now] - scene.timestamps[window_start]);
  Frame frame;
  frame.origin = target.xy[now];
  frame.x_hat =
      speed >= kStaticSpeed ? Eigen::Vector2d(displacement.normalized()) : Eigen::Vector2d(1, 0);
  frame.y_hat = Eigen::Vector2d(-frame.x_hat.y(), frame.x_hat.x());
  const double v = speed >= kStaticSpeed ? speed : 0.0;

  // Near: SPEC §2 step 1 against every other agent.
  for (size_t j = 0; j < scene.tracks.size() && !result.near; ++j) {
    if (static_cast<int>(j) == scene.target_index) continue;
    const io::Track& other = scene.tracks[j];
    for (int t1 = now + 1; t1 < steps && !result.near; ++t1) {
      if (!target.valid[t1]) continue;
      for (int t2 = now + 1; t2 < steps; ++t2) {
        if (other.valid[t2] && (target.xy[t1] - other.xy[t2]).norm() < o.near_m) {
          result.near = true;
          break;
        }
      }
    }
  }

  const HeldRun flow = RunHeld(scene, frame, o, now, last, v, /*accel=*/0.0);
  result.has_leader = flow.has_leader;
  result.has_crossing = flow.has_crossing;
  const double free_s = flow.free_s, held_s = flow.held_s;
  const Eigen::Vector2d truth = frame.To(target.xy[last]);
  result.free_flow_fde = (truth - Eigen::Vector2d(free_s, 0)).norm();
  result.oracle_fde = (truth - Eigen::Vector2d(held_s, 0)).norm();
  result.departs = result.free_flow_fde > o.departure_m;
  result.hedged_free_flow_fde = result.hedged_oracle_fde = std::numeric_limits<double>::infinity();
  for (double accel : o.hedge_accelerations) {
    const HeldRun run = accel == 0 ? flow : RunHeld(scene, frame, o, now, last, v, accel);
    result.hedged_free_flow_fde =
        std::min(result.hedged_free_flow_fde, (truth - Eigen::Vector2d(run.free_s, 0)).norm());
    result.hedged_oracle_fde =
        std::min(result.hedged_oracle_fde, (truth - Eigen::Vector2d(run.held_s, 0)).norm());
  }
  return result;
}

double InteractionSignalSummary::oracle_gain() const {
  return free_flow_fde > 0 ? 1 - oracle_fde / free_flow_fde : 0;
}

double InteractionSignalSummary::applies_oracle_gain() const {
  return applies_free_flow_fde > 0 ? 1 - applies_oracle_fde / applies_free_flow_fde : 0;
}

double InteractionSignalSummary::hedged_oracle_gain() const {
  return hedged_free_flow_fde > 0 ? 1 - hedged_oracle_fde / hedged_free_flow_fde : 0;
}

std::string InteractionSignalSummary::ToJson() const {
  nlohmann::ordered_json j;
  j["scenes"] = scenes;
  j["measured"] = measured;
  j["departs_share"] = Ratio(departs, measured);
  j["near_share"] = Ratio(near, measured);
  j["departs_and_near_share"] = Ratio(departs_and_near, measured);
  j["departs_near_share_of_departing"] = Ratio(departs_and_near, departs);
  j["leader_share"] = Ratio(with_leader, measured);
  j["crossing_share"] = Ratio(with_crossing, measured);
  j["oracle_applies_share"] = Ratio(oracle_applies, measured);
  j["free_flow_fde"] = free_flow_fde;
  j["oracle_fde"] = oracle_fde;
  j["oracle_gain"] = oracle_gain();
  j["applies_free_flow_fde"] = applies_free_flow_fde;
  j["applies_oracle_fde"] = applies_oracle_fde;
  j["applies_oracle_gain"] = applies_oracle_gain();
  j["hedged_free_flow_fde"] = hedged_free_flow_fde;
  j["hedged_oracle_fde"] = hedged_oracle_fde;
  j["hedged_oracle_gain"] = hedged_oracle_gain();
  return j.dump(2) + "\n";
}

std::string InteractionSignalSummary::Table() const {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1);
  auto pct = [&](int n, int of) { return 100.0 * Ratio(n, of); };
  out << "targets measured        " << measured << " of " << scenes << " scenes\n"
      << "departs from free flow  " << pct(departs, measured) << " %\n"
      << "agent near its path     " << pct(near, measured) << " %\n"
      << "departs, agent near     " << pct(departs_and_near, measured) << " % ("
      << pct(departs_and_near, departs) << " % of departing)\n"
      << "held by a leader        " << pct(with_leader, measured) << " %\n"
      << "held by a crossing one  " << pct(with_crossing, measured) << " %\n"
      << std::setprecision(3) << "mean FDE free flow      " << free_flow_fde << " m, oracle "
      << oracle_fde << " m (" << std::setprecision(1) << 100 * oracle_gain() << " % lower)\n"
      << std::setprecision(3) << "  where the oracle acts " << applies_free_flow_fde << " m -> "
      << applies_oracle_fde << " m (" << std::setprecision(1) << 100 * applies_oracle_gain()
      << " % lower, " << pct(oracle_applies, measured) << " % of targets)\n"
      << std::setprecision(3) << "best hedge hypothesis   " << hedged_free_flow_fde << " m, oracle "
      << hedged_oracle_fde << " m (" << std::setprecision(1) << 100 * hedged_oracle_gain()
      << " % lower)\n";
  return out.str();
}

InteractionSignalAccumulator::InteractionSignalAccumulator(const InteractionSignalOptions& options)
    : options_(options) {}

void InteractionSignalAccumulator::Add(const io::Scene& scene) {
  ++sums_.scenes;
  const TargetSignal t = MeasureTargetSignal(scene, options_);
  if (!t.valid) return;
  ++sums_.measured;
  sums_.departs += t.departs;
  sums_.near += t.near;
  sums_.departs_and_near += t.departs && t.near;
  sums_.with_leader += t.has_leader;
  sums_.with_crossing += t.has_crossing;
  sums_.free_flow_fde += t.free_flow_fde;
  sums_.oracle_fde += t.oracle_fde;
  sums_.hedged_free_flow_fde += t.hedged_free_flow_fde;
  sums_.hedged_oracle_fde += t.hedged_oracle_fde;
  if (t.has_leader || t.has_crossing) {
    ++sums_.oracle_applies;
    sums_.applies_free_flow_fde += t.free_flow_fde;
    sums_.applies_oracle_fde += t.oracle_fde;
  }
}

InteractionSignalSummary InteractionSignalAccumulator::Summary() const {
  InteractionSignalSummary s = sums_;
  if (s.measured > 0) {
    s.free_flow_fde /= s.measured;
    s.oracle_fde /= s.measured;
    s.hedged_free_flow_fde /= s.measured;
    s.hedged_oracle_fde /= s.measured;
  }
  if (s.oracle_applies > 0) {
    s.applies_free_flow_fde /= s.oracle_applies;
    s.applies_oracle_fde /= s.oracle_applies;
  }
  return s;
}

InteractionSignalSummary MeasureInteractionSignal(const std::vector<std::string>& files,
                                                  const InteractionSignalOptions& options,
                                                  int* skipped, std::vector<std::string>* messages,
                                                  int max_messages) {
  InteractionSignalAccumulator accumulator(options);
  *skipped = 0;
  for (const std::string& file : files) {
    io::Scene scene;
    std::string error;
    if (!io::ReadArgoverseCsv(file, &scene, &error)) {
      if ((*skipped)++ < max_messages) messages->push_back(error);
      continue;
    }
    accumulator.Add(scene);
  }
  return accumulator.Summary();
}

}  // namespace ssli::interact
