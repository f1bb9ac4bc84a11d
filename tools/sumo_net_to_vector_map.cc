#include "tools/sumo_net_to_vector_map.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include <pugixml.hpp>

#include "io/atomic_file.h"

namespace ssli::tools {
namespace {

// x rounded to a multiple of r; divides by 1/r when that is an integer
// (1 mm: / 1000), so the result is the double nearest the decimal.
double RoundTo(double x, double r) {
  const double inverse = std::round(1.0 / r);
  if (std::abs(inverse * r - 1.0) < 1e-12) return std::round(x * inverse) / inverse;
  return std::round(x / r) * r;
}

// SUMO road vehicle classes that count as motor vehicles for the map.
const std::set<std::string>& MotorClasses() {
  static const std::set<std::string> classes = {
      "private", "emergency",  "authority", "army",     "vip",      "passenger",
      "hov",     "taxi",       "bus",       "coach",    "delivery", "truck",
      "trailer", "motorcycle", "moped",     "evehicle", "custom1",  "custom2"};
  return classes;
}

std::vector<std::string> SplitWords(const std::string& text) {
  std::vector<std::string> words;
  std::istringstream in(text);
  std::string w;
  while (in >> w) words.push_back(w);
  return words;
}

using Polyline = std::vector<Eigen::Vector2d>;

double PolylineLength(const Polyline& line) {
  double length = 0.0;
  for (size_t i = 1; i < line.size(); ++i) length += (line[i] - line[i - 1]).norm();
  return length;
}

// Position at arc length s (clamped to the ends).
Eigen::Vector2d PointAt(const Polyline& line, double s) {
  if (s <= 0.0) return line.front();
  for (size_t i = 1; i < line.size(); ++i) {
    const double seg = (line[i] - line[i - 1]).norm();
    if (s <= seg && seg > 0.0) return line[i - 1] + (s / seg) * (line[i] - line[i - 1]);
    s -= seg;
  }
  return line.back();
}

// The part of `line` between arc lengths s0 < s1, keeping inner vertices.
Polyline SubPolyline(const Polyline& line, double s0, double s1) {
  Polyline out = {PointAt(line, s0)};
  double s = 0.0;
  for (size_t i = 1; i < line.size(); ++i) {
    s += (line[i] - line[i - 1]).norm();
    if (s > s0 && s < s1) out.push_back(line[i]);
  }
  out.push_back(PointAt(line, s1));
  return out;
}

Polyline Resample(const Polyline& line, int points) {
  const double length = PolylineLength(line);
  Polyline out;
  for (int i = 0; i < points; ++i) out.push_back(PointAt(line, length * i / (points - 1)));
  return out;
}

Polyline WithoutDuplicates(const Polyline& line) {
  Polyline out;
  for (const Eigen::Vector2d& p : line)
    if (out.empty() || (p - out.back()).norm() > 1e-9) out.push_back(p);
  return out;
}

bool ParseShape(const std::string& text, Polyline* shape) {
  shape->clear();
  for (const std::string& point : SplitWords(text)) {
    double xy[2];
    const char* p = point.data();
    const char* end = point.data() + point.size();
    for (int k = 0; k < 2; ++k) {
      auto [next, ec] = std::from_chars(p, end, xy[k]);
      if (ec != std::errc() || !std::isfinite(xy[k])) return false;
      p = next;
      if (k == 0) {
        if (p == end || *p != ',') return false;
        ++p;
      }
    }
    // An optional ",z" follows; the map is 2D.
    if (p != end && *p != ',') return false;
    shape->emplace_back(xy[0], xy[1]);
  }
  return shape->size() >= 2;
}

bool ParseInt(const char* text, int* value) {
  const char* end = text + std::char_traits<char>::length(text);
  auto [ptr, ec] = std::from_chars(text, end, *value);
  return ec == std::errc() && ptr == end && ptr != text;
}

struct NetLane {
  std::string id;
  std::string edge;
  int index = 0;
  bool internal = false;
  bool included = false;
  bool degenerate = false;  // zero-length shape: bridged, not mapped
  Polyline shape;
  // Filled from connections.
  io::TurnDirection turn = io::TurnDirection::kNone;
  bool signalised = false;       // internal: its connection has a tl
  bool ends_at_signal = false;   // normal: an outgoing connection has a tl
  bool has_turn_source = false;  // internal: a connection set `turn`
  std::vector<int> successors;   // NetLane indices, connection order
  // Map lanes made from it.
  std::vector<int64_t> pieces;
};

io::TurnDirection TurnFromDir(const std::string& dir) {
  if (dir == "l" || dir == "L") return io::TurnDirection::kLeft;
  if (dir == "r" || dir == "R") return io::TurnDirection::kRight;
  return io::TurnDirection::kNone;
}

void AddUnique(std::vector<int64_t>* list, int64_t id) {
  if (std::find(list->begin(), list->end(), id) == list->end()) list->push_back(id);
}

}  // namespace

bool SumoNetConversionOptions::IsValid(std::string* error) const {
  if (points_per_lane == 1 || points_per_lane < 0) {
    *error = "net conversion: points_per_lane must be 0 (keep shapes) or >= 2";
    return false;
  }
  if (!(coordinate_resolution >= 0.0)) {
    *error = "net conversion: coordinate_resolution must be >= 0";
    return false;
  }
  if (!std::isfinite(max_lane_length)) {
    *error = "net conversion: max_lane_length must be finite";
    return false;
  }
  return true;
}

bool PermitsMotorVehicles(const std::string& allow, const std::string& disallow) {
  const std::set<std::string>& motor = MotorClasses();
  if (!allow.empty()) {
    for (const std::string& c : SplitWords(allow))
      if (c == "all" || motor.count(c)) return true;
    return false;
  }
  if (!disallow.empty()) {
    const std::vector<std::string> words = SplitWords(disallow);
    const std::set<std::string> banned(words.begin(), words.end());
    if (banned.count("all")) return false;
    for (const std::string& c : motor)
      if (!banned.count(c)) return true;
    return false;
  }
  return true;
}

bool ConvertSumoNetToVectorMap(const std::string& net_path, const SumoNetConversionOptions& options,
                               const std::string& city, io::VectorMap* map,
                               std::vector<SumoLaneMapping>* mapping, std::string* error) {
  std::string xml;
  if (!io::ReadFileToString(net_path, &xml, error)) return false;
  return ConvertSumoNetXmlToVectorMap(xml, net_path, options, city, map, mapping, error);
}

bool ConvertSumoNetXmlToVectorMap(const std::string& xml, const std::string& display_path,
                                  const SumoNetConversionOptions& options, const std::string& city,
                                  io::VectorMap* map, std::vector<SumoLaneMapping>* mapping,
                                  std::string* error) {
  if (!options.IsValid(error)) return false;
  auto line_of = [&](ptrdiff_t offset) {
    if (offset < 0) return std::string("?");
    return std::to_string(
        1 + std::count(xml.begin(), xml.begin() + std::min<size_t>(offset, xml.size()), '\n'));
  };
  auto fail_at = [&](const pugi::xml_node& node, const std::string& problem) {
    *error = display_path + ":" + line_of(node.offset_debug()) + ": " + problem;
    return false;
  };
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(xml.data(), xml.size());
  if (!parsed) {
    *error = display_path + ":" + line_of(parsed.offset) + ": " + parsed.description();
    return false;
  }
  const pugi::xml_node net = doc.child("net");
  if (!net) {
    *error = display_path + ": no <net> root element (not a SUMO network)";
    return false;
  }

  // Lanes.
  std::vector<NetLane> lanes;
  std::unordered_map<std::string, int> lane_index;
  std::map<std::string, std::vector<int>> edge_lanes;  // edge -> lanes in file order
  std::vector<std::string> edge_order;
  for (pugi::xml_node edge : net.children("edge")) {
    const std::string function = edge.attribute("function").value();
    const bool internal = function == "internal";
    const bool road = function.empty() || function == "normal" || internal;
    const std::string edge_id = edge.attribute("id").value();
    if (edge_id.empty()) return fail_at(edge, "<edge> without id");
    edge_order.push_back(edge_id);
    for (pugi::xml_node lane : edge.children("lane")) {
      NetLane l;
      l.id = lane.attribute("id").value();
      l.edge = edge_id;
      l.internal = internal;
      if (l.id.empty()) return fail_at(lane, "<lane> without id");
      if (!ParseInt(lane.attribute("index").value(), &l.index)) {
        return fail_at(lane, "lane '" + l.id + "': bad index");
      }
      if (!ParseShape(lane.attribute("shape").value(), &l.shape)) {
        return fail_at(lane, "lane '" + l.id + "': shape needs >= 2 points \"x,y x,y ...\"");
      }
      l.shape = WithoutDuplicates(l.shape);
      l.included = road && PermitsMotorVehicles(lane.attribute("allow").value(),
                                                lane.attribute("disallow").value());
      if (l.included && l.shape.size() < 2) {
        l.included = false;
        l.degenerate = true;
      }
      if (lane_index.count(l.id)) return fail_at(lane, "duplicate lane id '" + l.id + "'");
      lane_index[l.id] = static_cast<int>(lanes.size());
      edge_lanes[edge_id].push_back(static_cast<int>(lanes.size()));
      lanes.push_back(std::move(l));
    }
  }

  // Connections.
  struct InternalLink {
    int from, via;
  };
  std::vector<InternalLink> internal_links;
  for (pugi::xml_node c : net.children("connection")) {
    const std::string from = c.attribute("from").value();
    const std::string to = c.attribute("to").value();
    int from_lane = 0, to_lane = 0;
    if (!ParseInt(c.attribute("fromLane").value(), &from_lane) ||
        !ParseInt(c.attribute("toLane").value(), &to_lane)) {
      return fail_at(c, "connection " + from + " -> " + to + ": bad fromLane/toLane");
    }
    const std::string from_id = from + "_" + std::to_string(from_lane);
    const std::string via_id = c.attribute("via").value();
    const std::string target_id = via_id.empty() ? to + "_" + std::to_string(to_lane) : via_id;
    auto from_it = lane_index.find(from_id);
    auto target_it = lane_index.find(target_id);
    if (from_it == lane_index.end() || target_it == lane_index.end()) {
      return fail_at(c, "connection names unknown lane '" +
                            (from_it == lane_index.end() ? from_id : target_id) + "'");
    }
    NetLane& source = lanes[from_it->second];
    NetLane& target = lanes[target_it->second];
    const bool signalised = !std::string(c.attribute("tl").value()).empty();
    if (!source.internal && signalised) source.ends_at_signal = true;
    if (target.internal && !via_id.empty()) {
      if (!target.has_turn_source) {
        target.turn = TurnFromDir(c.attribute("dir").value());
        target.has_turn_source = true;
      }
      target.signalised = target.signalised || signalised;
      if (source.internal) internal_links.push_back({from_it->second, target_it->second});
    }
    if (std::find(source.successors.begin(), source.successors.end(), target_it->second) ==
        source.successors.end()) {
      source.successors.push_back(target_it->second);
    }
  }
  // Later parts of split internal lanes inherit the signal of the first part.
  for (bool changed = true; changed;) {
    changed = false;
    for (const InternalLink& link : internal_links) {
      if (lanes[link.from].signalised && !lanes[link.via].signalised) {
        lanes[link.via].signalised = true;
        changed = true;
      }
    }
  }

  // Map lanes (pieces), ids in file order.
  *map = io::VectorMap();
  map->city = city;
  mapping->clear();
  std::vector<io::Lane> out;
  int64_t next_id = 1;
  for (const std::string& edge_id : edge_order) {
    const std::vector<int>& members = edge_lanes[edge_id];
    double longest = 0.0;
    for (int li : members)
      if (lanes[li].included) longest = std::max(longest, PolylineLength(lanes[li].shape));
    for (int li : members) {
      NetLane& l = lanes[li];
      if (!l.included) continue;
      const double length = PolylineLength(l.shape);
      int pieces = 1;
      if (!l.internal && options.max_lane_length > 0.0 && longest > options.max_lane_length) {
        pieces = static_cast<int>(std::ceil(longest / options.max_lane_length - 1e-9));
      }
      for (int p = 0; p < pieces; ++p) {
        io::Lane lane;
        lane.id = next_id++;
        Polyline part = pieces == 1
                            ? l.shape
                            : SubPolyline(l.shape, length * p / pieces, length * (p + 1) / pieces);
        lane.centerline = options.points_per_lane > 0 ? Resample(part, options.points_per_lane)
                                                      : WithoutDuplicates(part);
        if (options.coordinate_resolution > 0.0) {
          const double r = options.coordinate_resolution;
          for (Eigen::Vector2d& q : lane.centerline) {
            q = Eigen::Vector2d(RoundTo(q.x(), r), RoundTo(q.y(), r));
          }
        }
        if (lane.centerline.size() < 2) lane.centerline = {part.front(), part.back()};
        lane.is_intersection = l.internal;
        lane.turn_direction = l.internal ? l.turn : io::TurnDirection::kNone;
        lane.has_traffic_control =
            l.internal ? l.signalised : (p == pieces - 1 && l.ends_at_signal);
        l.pieces.push_back(lane.id);
        mapping->push_back({lane.id, l.id, p, pieces});
        out.push_back(std::move(lane));
      }
    }
  }
  std::unordered_map<int64_t, int> out_index;
  for (int i = 0; i < static_cast<int>(out.size()); ++i) out_index[out[i].id] = i;
  auto lane_of = [&](int64_t id) -> io::Lane& { return out[out_index.at(id)]; };

  // Links: pieces chained, then connections last piece -> first piece.
  for (const NetLane& l : lanes) {
    if (!l.included) continue;
    for (size_t p = 1; p < l.pieces.size(); ++p) {
      AddUnique(&lane_of(l.pieces[p - 1]).successors, l.pieces[p]);
      AddUnique(&lane_of(l.pieces[p]).predecessors, l.pieces[p - 1]);
    }
    // Successors, looking through degenerate lanes.
    std::vector<int> pending(l.successors.rbegin(), l.successors.rend());
    std::set<int> seen;
    while (!pending.empty()) {
      const int s = pending.back();
      pending.pop_back();
      if (!seen.insert(s).second) continue;
      const NetLane& next = lanes[s];
      if (next.degenerate) {
        pending.insert(pending.end(), next.successors.rbegin(), next.successors.rend());
        continue;
      }
      if (!next.included) continue;
      AddUnique(&lane_of(l.pieces.back()).successors, next.pieces.front());
      AddUnique(&lane_of(next.pieces.front()).predecessors, l.pieces.back());
    }
  }
  // Neighbours within an edge (index + 1 is to the left).
  for (const std::string& edge_id : edge_order) {
    std::map<int, const NetLane*> by_index;
    for (int li : edge_lanes[edge_id])
      if (lanes[li].included && !lanes[li].internal) by_index[lanes[li].index] = &lanes[li];
    for (const auto& [index, l] : by_index) {
      auto left = by_index.find(index + 1);
      auto right = by_index.find(index - 1);
      for (size_t p = 0; p < l->pieces.size(); ++p) {
        io::Lane& lane = lane_of(l->pieces[p]);
        if (left != by_index.end() && p < left->second->pieces.size()) {
          lane.l_neighbor_id = left->second->pieces[p];
        }
        if (right != by_index.end() && p < right->second->pieces.size()) {
          lane.r_neighbor_id = right->second->pieces[p];
        }
      }
    }
  }
  for (io::Lane& lane : out) map->AddLane(std::move(lane));
  return true;
}

bool WriteLaneMappingCsv(const std::vector<SumoLaneMapping>& mapping, const std::string& path,
                         std::string* error) {
  std::ostringstream out;
  out << "lane_id,sumo_lane,piece,pieces\n";
  for (const SumoLaneMapping& m : mapping) {
    out << m.lane_id << "," << m.sumo_lane << "," << m.piece << "," << m.pieces << "\n";
  }
  return io::WriteFileAtomically(path, out.str(), error);
}

}  // namespace ssli::tools
