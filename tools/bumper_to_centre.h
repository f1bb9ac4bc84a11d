// SUMO reports a vehicle's *front bumper*; Argoverse tracks are object
// centres. The centre is half the vehicle length behind the front, along the
// vehicle's heading. SUMO's raw `angle` jumps at lane-shape corners (a 10°
// jump moves a 4.6 m car's centre 0.4 m sideways in one step: a 40 m/s^2
// spike), so the heading used is a Gaussian-weighted circular mean of the
// angle over neighbouring steps of the same contiguous run (SUMO_NOTES.md).
//
//   std::vector<Eigen::Vector2d> centre;
//   ssli::tools::ShiftBumperToCentre(front, angle_deg, valid, /*length=*/4.6,
//                             ssli::tools::BumperShiftOptions{}, &centre);
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace ssli::tools {

struct BumperShiftOptions {
  // Gaussian weights exp(-d^2 / (2 sigma^2)) over |d| <= half_window steps.
  double sigma_steps = 5.0;  // 0.5 s at 0.1 s steps
  int half_window = 15;      // 3 sigma
  bool IsValid(std::string* error) const;
};

// Unit heading vectors (city frame, x east, y north) for every valid step;
// entries at invalid steps are (0, 0). angle_deg is SUMO's angle: degrees
// clockwise from north, direction (sin a, cos a). The mean only uses steps
// connected to t without an invalid step in between (a teleport gap is a
// different run). All vectors must have the same size.
void SmoothSumoHeadings(const std::vector<double>& angle_deg, const std::vector<bool>& valid,
                        const BumperShiftOptions& options, std::vector<Eigen::Vector2d>* direction);

// centre[t] = front[t] - length / 2 * direction[t] for valid steps, with the
// direction from SmoothSumoHeadings; invalid steps are copied unchanged.
void ShiftBumperToCentre(const std::vector<Eigen::Vector2d>& front,
                         const std::vector<double>& angle_deg, const std::vector<bool>& valid,
                         double length, const BumperShiftOptions& options,
                         std::vector<Eigen::Vector2d>* centre);

}  // namespace ssli::tools
