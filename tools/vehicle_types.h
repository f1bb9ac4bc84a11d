// The road-user types the SUMO scenes are made of, one definition used both to
// write SUMO's vType file and to interpret FCD rows (class and length: FCD
// positions are front bumpers, so the converter needs each vehicle's length).
//
//   std::vector<ssli::tools::VehicleTypeSpec> types = ssli::tools::DefaultVehicleTypes();
//   ssli::tools::WriteVehicleTypesXml(types, work_dir + "/vtypes.add.xml", &error);
//   const ssli::tools::VehicleTypeSpec* t = ssli::tools::FindVehicleType(types, "truck");
#pragma once

#include <string>
#include <vector>

#include "io/scene.h"

namespace ssli::tools {

struct VehicleTypeSpec {
  std::string id;      // SUMO vType id, also randomTrips' trip prefix
  std::string vclass;  // SUMO vClass: passenger, truck, bus, bicycle, pedestrian
  io::AgentClass agent_class = io::AgentClass::kUnknown;
  double length = 5.0;  // m; FCD x,y is the front, the centre is length/2 behind
  double width = 1.8;   // m
  // Further vType attributes written verbatim, e.g. maxSpeedLat="1.5".
  std::string extra_attributes;
};

// car (4.6 m), truck (7.5 m), bus (12 m), bike (1.6 m), ped (0.215 m, SUMO's
// default pedestrian). Motor vehicles get a lateral speed of 1.5 m/s so that
// lane changes into turn bays are smooth under the sublane model
// (SUMO_NOTES.md).
std::vector<VehicleTypeSpec> DefaultVehicleTypes();

// The spec with this id, or nullptr.
const VehicleTypeSpec* FindVehicleType(const std::vector<VehicleTypeSpec>& types,
                                       const std::string& id);
// The pedestrian spec (persons in FCD carry no type attribute), or nullptr.
const VehicleTypeSpec* FindPedestrianType(const std::vector<VehicleTypeSpec>& types);

// Writes an <additional> file with one <vType> per spec.
bool WriteVehicleTypesXml(const std::vector<VehicleTypeSpec>& types, const std::string& path,
                          std::string* error);

}  // namespace ssli::tools
