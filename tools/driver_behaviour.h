// How SUMO's drivers of motor vehicles behave, as generator knobs (docs/design.md
// §9, "Driver knobs"): the Krauss model's driver imperfection and the reaction
// time. A driver who reacts late and brakes unevenly makes the follower's
// next seconds depend on what its leader does now, which the follower's own
// past does not yet show.
//
//   ssli::tools::DriverBehaviour driver;
//   driver.imperfection = 0.9;   // SUMO vType sigma
//   driver.reaction_time = 1.0;  // SUMO vType actionStepLength, s
//   std::vector<VehicleTypeSpec> types = WithDriverBehaviour(DefaultVehicleTypes(), driver);
#pragma once

#include <string>
#include <vector>

#include "tools/vehicle_types.h"

namespace ssli::tools {

struct DriverBehaviour {
  // Krauss sigma in [0, 1]: random braking below the safe speed each action
  // step. Negative: not written, SUMO's default (0.5).
  double imperfection = -1.0;
  // Seconds between a driver's decisions (SUMO actionStepLength), whole
  // seconds (see IsValid). 0: not written, one decision per step.
  double reaction_time = 0.0;

  bool IsDefault() const { return imperfection < 0.0 && reaction_time == 0.0; }
  bool IsValid(double step_length, std::string* error) const;
};

// `types` with the behaviour's vType attributes added to cars, trucks and
// buses (bicycles and pedestrians keep theirs). The default behaviour returns
// `types` unchanged, so data made before these knobs keeps its bytes.
std::vector<VehicleTypeSpec> WithDriverBehaviour(std::vector<VehicleTypeSpec> types,
                                                 const DriverBehaviour& behaviour);

}  // namespace ssli::tools
