#include "tools/bumper_to_centre.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace ssli::tools {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(BumperToCentreTest, CarAlongPlusXIsShiftedBackHalfItsLength) {
  // SUMO angle 90 = east. Length 5: centre = front - 2.5 m in x.
  std::vector<Eigen::Vector2d> front;
  for (int t = 0; t < 10; ++t) front.emplace_back(10.0 + 1.4 * t, 3.0);
  const std::vector<double> angle(10, 90.0);
  const std::vector<bool> valid(10, true);
  std::vector<Eigen::Vector2d> centre;
  ShiftBumperToCentre(front, angle, valid, 5.0, BumperShiftOptions{}, &centre);
  ASSERT_EQ(centre.size(), 10u);
  for (int t = 0; t < 10; ++t) {
    EXPECT_NEAR(centre[t].x(), front[t].x() - 2.5, 1e-12);
    EXPECT_NEAR(centre[t].y(), 3.0, 1e-12);
  }
}

TEST(BumperToCentreTest, NorthAndSouthWest) {
  // angle 0 = north: centre 2.3 m south of the front; 225 = south-west:
  // centre 2.3 m to the north-east.
  const std::vector<Eigen::Vector2d> front = {{0.0, 0.0}};
  const std::vector<bool> valid = {true};
  std::vector<Eigen::Vector2d> centre;
  ShiftBumperToCentre(front, {0.0}, valid, 4.6, BumperShiftOptions{}, &centre);
  EXPECT_NEAR(centre[0].x(), 0.0, 1e-12);
  EXPECT_NEAR(centre[0].y(), -2.3, 1e-12);
  ShiftBumperToCentre(front, {225.0}, valid, 4.6, BumperShiftOptions{}, &centre);
  EXPECT_NEAR(centre[0].x(), 2.3 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(centre[0].y(), 2.3 / std::sqrt(2.0), 1e-12);
}

TEST(BumperToCentreTest, AngleJumpIsSmoothedWithGaussianWeights) {
  // A 10 degree jump at t = 10 (a lane-shape corner). With sigma = 2 steps
  // and half window 3, the heading at t = 9 is the weighted circular mean of
  // 90 (t = 6..9, offsets 3..0) and 80 (t = 10..12, offsets 1..3).
  const int n = 20;
  std::vector<double> angle(n);
  for (int t = 0; t < n; ++t) angle[t] = t < 10 ? 90.0 : 80.0;
  const std::vector<bool> valid(n, true);
  BumperShiftOptions options;
  options.sigma_steps = 2.0;
  options.half_window = 3;
  std::vector<Eigen::Vector2d> direction;
  SmoothSumoHeadings(angle, valid, options, &direction);
  auto w = [](int d) { return std::exp(-d * d / 8.0); };
  const double w90 = w(0) + w(1) + w(2) + w(3), w80 = w(1) + w(2) + w(3);
  const double sx = w90 * std::sin(90 * kDeg) + w80 * std::sin(80 * kDeg);
  const double sy = w90 * std::cos(90 * kDeg) + w80 * std::cos(80 * kDeg);
  const double expected = std::atan2(sx, sy) / kDeg;  // SUMO convention
  const double got = std::atan2(direction[9].x(), direction[9].y()) / kDeg;
  EXPECT_NEAR(got, expected, 1e-9);
  EXPECT_GT(got, 85.0);  // between the two, nearer the side with more weight
  EXPECT_LT(got, 90.0);
  // Far from the jump the heading is exact.
  EXPECT_NEAR(std::atan2(direction[2].x(), direction[2].y()) / kDeg, 90.0, 1e-9);
  EXPECT_NEAR(std::atan2(direction[17].x(), direction[17].y()) / kDeg, 80.0, 1e-9);
  EXPECT_NEAR(direction[9].norm(), 1.0, 1e-12);
}

TEST(BumperToCentreTest, GapsSeparateRuns) {
  // Steps 0-2 head east, step 3 missing (a teleport), steps 4-6 head north:
  // no step borrows heading across the gap.
  const std::vector<double> angle = {90, 90, 90, 0, 0, 0, 0};
  const std::vector<bool> valid = {true, true, true, false, true, true, true};
  std::vector<Eigen::Vector2d> direction;
  SmoothSumoHeadings(angle, valid, BumperShiftOptions{}, &direction);
  EXPECT_NEAR(direction[2].x(), 1.0, 1e-12);
  EXPECT_NEAR(direction[2].y(), 0.0, 1e-12);
  EXPECT_NEAR(direction[4].x(), 0.0, 1e-12);
  EXPECT_NEAR(direction[4].y(), 1.0, 1e-12);
  EXPECT_EQ(direction[3], Eigen::Vector2d::Zero());
}

}  // namespace
}  // namespace ssli::tools
