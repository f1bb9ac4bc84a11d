#include "tools/arterial_network.h"

#include <sstream>

#include "io/atomic_file.h"

namespace ssli::tools {
namespace {

struct PlainNode {
  const char* id;
  double x, y;
  const char* type;
};

struct PlainEdge {
  const char* id;
  const char* from;
  const char* to;
  int lanes;
  double speed;  // m/s
  int priority;
  // Geometry; empty = straight between the nodes. An approach to a turn bay
  // runs one lane width (3.2 m) to the right of the road centre, so that the
  // bay edge after it, on the centre line, adds its extra lane on the *left*
  // (as netgenerate --turn-lanes does); away from the fringe the shift is a
  // 60 m taper.
  const char* shape = "";
};

// Nodes: B* are bay starts (an approach widens by the left-turn lane there),
// R1 the on-ramp merge, D1 where the acceleration lane ends, D2 the off-ramp
// diverge and the westbound widening.
constexpr PlainNode kNodes[] = {
    {"W", 0, 0, "priority"},         {"B1w", 250, 0, "priority"},
    {"J1", 350, 0, "traffic_light"}, {"B1e", 450, 0, "priority"},
    {"N1", 350, 300, "priority"},    {"B1n", 350, 100, "priority"},
    {"S1", 350, -300, "priority"},   {"B1s", 350, -100, "priority"},
    {"R1s", 470, -220, "priority"},  {"R1", 620, -2, "priority"},
    {"D1", 820, 0, "priority"},      {"J2", 1050, 0, "priority"},
    {"N2", 1080, 260, "priority"},   {"S2", 1030, -260, "priority"},
    {"D2", 1250, 0, "priority"},     {"X1", 1420, -200, "priority"},
    {"B3w", 1450, 0, "priority"},    {"J3", 1550, 0, "traffic_light"},
    {"B3e", 1650, 0, "priority"},    {"N3", 1550, 300, "priority"},
    {"B3n", 1550, 100, "priority"},  {"S3", 1550, -300, "priority"},
    {"B3s", 1550, -100, "priority"}, {"E", 1900, 0, "priority"},
};

constexpr double kUrban = 13.89;  // 50 km/h
constexpr double kMinor = 11.11;  // 40 km/h

constexpr PlainEdge kEdges[] = {
    // Eastbound arterial.
    {"eb0", "W", "B1w", 3, kUrban, 3, "0,-3.2 250,-3.2"},
    {"eb1", "B1w", "J1", 4, kUrban, 3},
    {"eb2", "J1", "R1", 3, kUrban, 3},
    {"eb3", "R1", "D1", 4, kUrban, 3},
    {"eb4", "D1", "J2", 3, kUrban, 3},
    {"eb5", "J2", "D2", 3, kUrban, 3},
    {"eb6", "D2", "B3w", 3, kUrban, 3, "1250,0 1310,-3.2 1450,-3.2"},
    {"eb7", "B3w", "J3", 4, kUrban, 3},
    {"eb8", "J3", "E", 3, kUrban, 3},
    // Westbound arterial.
    {"wb0", "E", "B3e", 2, kUrban, 3, "1900,3.2 1650,3.2"},
    {"wb1", "B3e", "J3", 3, kUrban, 3},
    {"wb2", "J3", "D2", 2, kUrban, 3},
    {"wb3", "D2", "J2", 3, kUrban, 3},
    {"wb4", "J2", "B1e", 3, kUrban, 3, "1050,0 990,3.2 450,3.2"},
    {"wb5", "B1e", "J1", 4, kUrban, 3},
    {"wb6", "J1", "W", 2, kUrban, 3},
    // Ramps.
    {"ramp_on", "R1s", "R1", 1, kUrban, 2},
    {"ramp_off", "D2", "X1", 1, kUrban, 2},
    // Signalised cross streets with bays.
    {"sb1a", "N1", "B1n", 2, kUrban, 2, "346.8,300 346.8,100"},
    {"sb1b", "B1n", "J1", 3, kUrban, 2},
    {"sb1c", "J1", "S1", 2, kUrban, 2},
    {"nb1a", "S1", "B1s", 2, kUrban, 2, "353.2,-300 353.2,-100"},
    {"nb1b", "B1s", "J1", 3, kUrban, 2},
    {"nb1c", "J1", "N1", 2, kUrban, 2},
    {"sb3a", "N3", "B3n", 2, kUrban, 2, "1546.8,300 1546.8,100"},
    {"sb3b", "B3n", "J3", 3, kUrban, 2},
    {"sb3c", "J3", "S3", 2, kUrban, 2},
    {"nb3a", "S3", "B3s", 2, kUrban, 2, "1553.2,-300 1553.2,-100"},
    {"nb3b", "B3s", "J3", 3, kUrban, 2},
    {"nb3c", "J3", "N3", 2, kUrban, 2},
    // The minor road of the priority junction J2.
    {"sb2a", "N2", "J2", 1, kMinor, 1},
    {"sb2b", "J2", "S2", 1, kMinor, 1},
    {"nb2a", "S2", "J2", 1, kMinor, 1},
    {"nb2b", "J2", "N2", 1, kMinor, 1},
};

}  // namespace

bool WriteArterialPlainXml(const std::string& prefix, std::string* error) {
  std::ostringstream nodes;
  nodes << "<nodes>\n";
  for (const PlainNode& n : kNodes) {
    nodes << "    <node id=\"" << n.id << "\" x=\"" << n.x << "\" y=\"" << n.y << "\" type=\""
          << n.type << "\"/>\n";
  }
  nodes << "</nodes>\n";
  std::ostringstream edges;
  edges << "<edges>\n";
  for (const PlainEdge& e : kEdges) {
    edges << "    <edge id=\"" << e.id << "\" from=\"" << e.from << "\" to=\"" << e.to
          << "\" numLanes=\"" << e.lanes << "\" speed=\"" << e.speed << "\" priority=\""
          << e.priority << "\"";
    if (*e.shape != '\0') edges << " shape=\"" << e.shape << "\"";
    edges << "/>\n";
  }
  edges << "</edges>\n";
  // The acceleration lane (eb3 lane 0, fed by the ramp) ends at D1: vehicles
  // merge by changing lanes, as on a real on-ramp (netconvert's own guess
  // would zip three lanes into the leftmost). Indices are before sidewalks
  // are added.
  const std::string connections =
      "<connections>\n"
      "    <connection from=\"eb3\" to=\"eb4\" fromLane=\"1\" toLane=\"0\"/>\n"
      "    <connection from=\"eb3\" to=\"eb4\" fromLane=\"2\" toLane=\"1\"/>\n"
      "    <connection from=\"eb3\" to=\"eb4\" fromLane=\"3\" toLane=\"2\"/>\n"
      // Westbound widening at D2: the two lanes run straight on and the
      // added lane (wb3 lane 0, on the right) is entered by lane changes;
      // the guess would shift both lanes 3.2 m sideways inside the junction.
      "    <connection from=\"wb2\" to=\"wb3\" fromLane=\"0\" toLane=\"1\"/>\n"
      "    <connection from=\"wb2\" to=\"wb3\" fromLane=\"1\" toLane=\"2\"/>\n"
      "</connections>\n";
  return io::WriteFileAtomically(prefix + ".nod.xml", nodes.str(), error) &&
         io::WriteFileAtomically(prefix + ".edg.xml", edges.str(), error) &&
         io::WriteFileAtomically(prefix + ".con.xml", connections, error);
}

}  // namespace ssli::tools
