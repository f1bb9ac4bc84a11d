#include "tools/driver_behaviour.h"

#include <cmath>
#include <sstream>

namespace ssli::tools {
namespace {

bool IsMotorVehicle(io::AgentClass c) {
  return c == io::AgentClass::kCar || c == io::AgentClass::kTruck || c == io::AgentClass::kBus;
}

}  // namespace

bool DriverBehaviour::IsValid(double step_length, std::string* error) const {
  if (imperfection > 1.0) {
    *error = "--driver_imperfection must be in [0, 1] (negative: SUMO's default)";
    return false;
  }
  if (reaction_time < 0.0 || reaction_time > 5.0) {
    *error = "--reaction_time must be in [0, 5] s (0: SUMO's default)";
    return false;
  }
  // randomTrips --validate routes the trips with duarouter, which copies each
  // vType into the trip file SUMO reads and rounds actionStepLength to its own
  // 1 s step (1.5 s became 1.00): only whole seconds reach the simulation.
  if (reaction_time > 0.0 && reaction_time != std::round(reaction_time)) {
    std::ostringstream out;
    out << "--reaction_time " << reaction_time
        << " s is not a whole number of seconds (duarouter rounds SUMO's actionStepLength to 1 s)";
    *error = out.str();
    return false;
  }
  if (reaction_time > 0.0) {
    const double steps = reaction_time / step_length;
    if (std::abs(steps - std::round(steps)) > 1e-6) {
      std::ostringstream out;
      out << "--reaction_time " << reaction_time << " s is not a multiple of the step length "
          << step_length << " s";
      *error = out.str();
      return false;
    }
  }
  return true;
}

std::vector<VehicleTypeSpec> WithDriverBehaviour(std::vector<VehicleTypeSpec> types,
                                                 const DriverBehaviour& behaviour) {
  if (behaviour.IsDefault()) return types;
  std::ostringstream attributes;
  if (behaviour.imperfection >= 0.0) attributes << "sigma=\"" << behaviour.imperfection << "\"";
  if (behaviour.reaction_time > 0.0) {
    if (behaviour.imperfection >= 0.0) attributes << " ";
    attributes << "actionStepLength=\"" << behaviour.reaction_time << "\"";
  }
  for (VehicleTypeSpec& t : types) {
    if (!IsMotorVehicle(t.agent_class)) continue;
    if (!t.extra_attributes.empty()) t.extra_attributes += " ";
    t.extra_attributes += attributes.str();
  }
  return types;
}

}  // namespace ssli::tools
