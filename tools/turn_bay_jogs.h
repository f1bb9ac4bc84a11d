// Removes the sideways "jog" links that feed turn bays.
//
// netgenerate --turn-lanes (and any edge that widens in front of a junction)
// splits the approach: a plain edge A runs into a wider edge B that adds the
// bay on the left. SUMO connects A's leftmost lane to both B's matching lane
// and the new bay lane, the latter through a 3.5 m sideways jog within ~8 m
// that gives > 50 m/s^2 lateral spikes (SUMO_NOTES.md). Deleting that link
// makes vehicles lane-change into the bay instead.
//
// Rule: for a normal edge A whose connections to normal edges all go to one
// edge B with more lanes than A, a from-lane with several connections into B
// loses those whose toLane >= A's lane count (the added lanes). Lane counts
// and indices include sidewalks, exactly as in the .net.xml.
//
//   int deleted = 0;
//   if (!ssli::tools::WriteTurnBayJogDeletions(net_path, work_dir + "/jogs.con.xml", &deleted,
//   &error))
//     ...
//   // netconvert --sumo-net-file net.xml --connection-files jogs.con.xml ...
#pragma once

#include <string>
#include <vector>

namespace ssli::tools {

struct ConnectionDeletion {
  std::string from, to;
  int from_lane = 0, to_lane = 0;
  bool operator==(const ConnectionDeletion&) const = default;
};

// Finds the jog links of a SUMO network given as XML text.
bool FindTurnBayJogs(const std::string& net_xml, const std::string& display_path,
                     std::vector<ConnectionDeletion>* deletions, std::string* error);

// Reads `net_path`, writes a netconvert connection file of <delete/> entries
// (possibly empty) and reports how many links it deletes.
bool WriteTurnBayJogDeletions(const std::string& net_path, const std::string& connection_path,
                              int* num_deleted, std::string* error);

}  // namespace ssli::tools
