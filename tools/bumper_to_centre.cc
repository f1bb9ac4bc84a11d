#include "tools/bumper_to_centre.h"

#include <cmath>
#include <numbers>
#include <string>

#include <glog/logging.h>

namespace ssli::tools {

bool BumperShiftOptions::IsValid(std::string* error) const {
  if (!(sigma_steps > 0.0)) {
    *error = "bumper shift: sigma_steps must be > 0";
    return false;
  }
  if (half_window < 0) {
    *error = "bumper shift: half_window must be >= 0";
    return false;
  }
  return true;
}

void SmoothSumoHeadings(const std::vector<double>& angle_deg, const std::vector<bool>& valid,
                        const BumperShiftOptions& options,
                        std::vector<Eigen::Vector2d>* direction) {
  const int n = static_cast<int>(angle_deg.size());
  CHECK_EQ(valid.size(), angle_deg.size());
  std::vector<double> weight(options.half_window + 1);
  for (int d = 0; d <= options.half_window; ++d) {
    weight[d] = std::exp(-0.5 * d * d / (options.sigma_steps * options.sigma_steps));
  }
  std::vector<Eigen::Vector2d> raw(n, Eigen::Vector2d::Zero());
  for (int t = 0; t < n; ++t) {
    if (!valid[t]) continue;
    const double a = angle_deg[t] * std::numbers::pi / 180.0;
    raw[t] = Eigen::Vector2d(std::sin(a), std::cos(a));
  }
  direction->assign(n, Eigen::Vector2d::Zero());
  for (int t = 0; t < n; ++t) {
    if (!valid[t]) continue;
    Eigen::Vector2d sum = raw[t];
    for (int d = 1; d <= options.half_window && t - d >= 0 && valid[t - d]; ++d) {
      sum += weight[d] * raw[t - d];
    }
    for (int d = 1; d <= options.half_window && t + d < n && valid[t + d]; ++d) {
      sum += weight[d] * raw[t + d];
    }
    const double norm = sum.norm();
    // Opposite headings cancelling exactly is the only way to get here.
    (*direction)[t] = norm > 1e-9 ? Eigen::Vector2d(sum / norm) : raw[t];
  }
}

void ShiftBumperToCentre(const std::vector<Eigen::Vector2d>& front,
                         const std::vector<double>& angle_deg, const std::vector<bool>& valid,
                         double length, const BumperShiftOptions& options,
                         std::vector<Eigen::Vector2d>* centre) {
  CHECK_EQ(front.size(), angle_deg.size());
  std::vector<Eigen::Vector2d> direction;
  SmoothSumoHeadings(angle_deg, valid, options, &direction);
  *centre = front;
  for (size_t t = 0; t < front.size(); ++t) {
    if (valid[t]) (*centre)[t] = front[t] - 0.5 * length * direction[t];
  }
}

}  // namespace ssli::tools
