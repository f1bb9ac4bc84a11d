#include "tools/turn_bay_jogs.h"

#include <map>
#include <set>
#include <sstream>

#include <pugixml.hpp>

#include "io/atomic_file.h"

namespace ssli::tools {

bool FindTurnBayJogs(const std::string& net_xml, const std::string& display_path,
                     std::vector<ConnectionDeletion>* deletions, std::string* error) {
  deletions->clear();
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(net_xml.data(), net_xml.size());
  if (!parsed) {
    *error = display_path + ": " + parsed.description();
    return false;
  }
  const pugi::xml_node net = doc.child("net");
  if (!net) {
    *error = display_path + ": no <net> root element";
    return false;
  }
  std::map<std::string, int> lane_count;  // normal edges only
  for (pugi::xml_node edge : net.children("edge")) {
    const std::string function = edge.attribute("function").value();
    if (!function.empty() && function != "normal") continue;
    int n = 0;
    for (pugi::xml_node lane : edge.children("lane")) {
      (void)lane;
      ++n;
    }
    lane_count[edge.attribute("id").value()] = n;
  }
  struct Link {
    std::string to;
    int from_lane, to_lane;
  };
  std::map<std::string, std::vector<Link>> links;  // from edge -> links to normal edges
  for (pugi::xml_node c : net.children("connection")) {
    const std::string from = c.attribute("from").value();
    const std::string to = c.attribute("to").value();
    if (!lane_count.count(from) || !lane_count.count(to)) continue;
    links[from].push_back({to, c.attribute("fromLane").as_int(), c.attribute("toLane").as_int()});
  }
  for (const auto& [from, list] : links) {
    std::set<std::string> targets;
    for (const Link& l : list) targets.insert(l.to);
    if (targets.size() != 1) continue;
    const std::string& to = *targets.begin();
    const int from_lanes = lane_count[from];
    if (lane_count[to] <= from_lanes) continue;
    std::map<int, int> fan_out;
    for (const Link& l : list) ++fan_out[l.from_lane];
    for (const Link& l : list) {
      if (fan_out[l.from_lane] > 1 && l.to_lane >= from_lanes) {
        deletions->push_back({from, to, l.from_lane, l.to_lane});
      }
    }
  }
  return true;
}

bool WriteTurnBayJogDeletions(const std::string& net_path, const std::string& connection_path,
                              int* num_deleted, std::string* error) {
  std::string xml;
  if (!io::ReadFileToString(net_path, &xml, error)) return false;
  std::vector<ConnectionDeletion> deletions;
  if (!FindTurnBayJogs(xml, net_path, &deletions, error)) return false;
  std::ostringstream out;
  out << "<connections>\n";
  for (const ConnectionDeletion& d : deletions) {
    out << "    <delete from=\"" << d.from << "\" to=\"" << d.to << "\" fromLane=\"" << d.from_lane
        << "\" toLane=\"" << d.to_lane << "\"/>\n";
  }
  out << "</connections>\n";
  *num_deleted = static_cast<int>(deletions.size());
  return io::WriteFileAtomically(connection_path, out.str(), error);
}

}  // namespace ssli::tools
