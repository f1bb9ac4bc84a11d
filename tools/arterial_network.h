// The hand-written "arterial" network: a 1.9 km east-west multi-lane
// arterial with merges, as SUMO plain XML (nodes, edges, connections) for
// netconvert.
//
// Eastbound (3 lanes): a signalised junction J1 with a left-turn bay, an
// on-ramp (1 lane) joining as an acceleration lane that ends at D1 (vehicles
// merge into the through lanes by changing lanes), a priority junction J2 with a one-lane minor
// road, an off-ramp at D2, and a second signalised junction J3 with a bay. Westbound: 2 lanes
// widening to 3 at D2, bays at J3 and J1, and a lane drop from 3 to 2 lanes
// after J1. Cross streets at J1/J3 have 2 lanes; all bays are ~100 m long.
//
//   std::string error;
//   if (!ssli::tools::WriteArterialPlainXml(work_dir + "/arterial", &error)) ...
//   // netconvert -n arterial.nod.xml -e arterial.edg.xml -x arterial.con.xml ...
#pragma once

#include <string>

namespace ssli::tools {

// Writes "<prefix>.nod.xml", "<prefix>.edg.xml" and "<prefix>.con.xml".
bool WriteArterialPlainXml(const std::string& prefix, std::string* error);

}  // namespace ssli::tools
