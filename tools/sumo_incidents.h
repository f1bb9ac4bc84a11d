// Collisions and teleports of a SUMO run, so scenes that contain them can be
// dropped: a teleported vehicle vanishes and reappears elsewhere, and with
// --collision.action warn colliding vehicles drive through each other.
//
// Sources: the --collision-output XML (<collision time=.. collider=.. victim=../>
// lines, every step of an overlap) and the --log file's teleport warnings
//   Warning: Teleporting vehicle 'car62'; waited too long (jam), lane='..', time=120.60.
//   Warning: Vehicle 'car62' ends teleporting on edge 'A1A2', time=130.00.
// Each incident is a point in time attached to one road user (a collision
// gives one for the collider and one for the victim).
//
//   ssli::tools::IncidentLog incidents;
//   ssli::tools::ReadCollisionOutput(dir + "/collisions.xml", &incidents, &error);
//   ssli::tools::ReadTeleportWarnings(dir + "/sumo.log", &incidents, &error);
//   if (const ssli::tools::Incident* i = incidents.Find("car62", 118.0, 125.0)) ...
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

namespace ssli::tools {

enum class IncidentKind { kCollision, kTeleport };
const char* IncidentKindName(IncidentKind kind);  // "collision", "teleport"

struct Incident {
  IncidentKind kind = IncidentKind::kCollision;
  double time = 0.0;  // simulation seconds
};

class IncidentLog {
 public:
  void Add(const std::string& object, IncidentKind kind, double time);
  // The first (earliest) incident of `object` with time in [begin, end], or
  // nullptr.
  const Incident* Find(const std::string& object, double begin, double end) const;
  int NumIncidents(IncidentKind kind) const;
  // Number of road users with at least one incident of this kind.
  int NumObjects(IncidentKind kind) const;

 private:
  std::unordered_map<std::string, std::vector<Incident>> by_object_;  // sorted by time
};

// Parses <collision .../> lines of a SUMO collision-output file.
bool ReadCollisionOutput(const std::string& path, IncidentLog* log, std::string* error);
// Parses teleport warnings ("Teleporting vehicle|person '<id>'" and
// "'<id>' ends teleporting") with their time=<seconds>.
bool ReadTeleportWarnings(const std::string& path, IncidentLog* log, std::string* error);

// Parsers of one line, exposed for tests. False if the line is not such a
// record; true with the ids (one for a teleport, collider then victim for a
// collision) and the time otherwise.
bool ParseCollisionLine(const std::string& line, std::vector<std::string>* objects, double* time);
bool ParseTeleportLine(const std::string& line, std::string* object, double* time);

}  // namespace ssli::tools
