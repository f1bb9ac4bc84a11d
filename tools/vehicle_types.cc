#include "tools/vehicle_types.h"

#include <sstream>

#include "io/atomic_file.h"

namespace ssli::tools {

std::vector<VehicleTypeSpec> DefaultVehicleTypes() {
  return {
      {"car", "passenger", io::AgentClass::kCar, 4.6, 1.8, "maxSpeedLat=\"1.5\""},
      {"truck", "truck", io::AgentClass::kTruck, 7.5, 2.4, "maxSpeedLat=\"1.5\""},
      {"bus", "bus", io::AgentClass::kBus, 12.0, 2.5, "maxSpeedLat=\"1.5\""},
      {"bike", "bicycle", io::AgentClass::kBicycle, 1.6, 0.65, "maxSpeedLat=\"1.0\""},
      {"ped", "pedestrian", io::AgentClass::kPedestrian, 0.215, 0.478, ""},
  };
}

const VehicleTypeSpec* FindVehicleType(const std::vector<VehicleTypeSpec>& types,
                                       const std::string& id) {
  for (const VehicleTypeSpec& t : types)
    if (t.id == id) return &t;
  return nullptr;
}

const VehicleTypeSpec* FindPedestrianType(const std::vector<VehicleTypeSpec>& types) {
  for (const VehicleTypeSpec& t : types)
    if (t.agent_class == io::AgentClass::kPedestrian) return &t;
  return nullptr;
}

bool WriteVehicleTypesXml(const std::vector<VehicleTypeSpec>& types, const std::string& path,
                          std::string* error) {
  std::ostringstream out;
  out << "<additional>\n";
  for (const VehicleTypeSpec& t : types) {
    out << "    <vType id=\"" << t.id << "\" vClass=\"" << t.vclass << "\" length=\"" << t.length
        << "\" width=\"" << t.width << "\"";
    if (!t.extra_attributes.empty()) out << " " << t.extra_attributes;
    out << "/>\n";
  }
  out << "</additional>\n";
  return io::WriteFileAtomically(path, out.str(), error);
}

}  // namespace ssli::tools
