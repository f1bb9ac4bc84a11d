// Argoverse v1 vector-map XML reader and writer (SPEC §1).
//
// Reader policy: the whole file is validated before *map is touched. Nodes
// may appear anywhere under the root (Argoverse writes them first); inside a
// <way>, <tag> and <nd> children may interleave (Argoverse writes
// predecessor/successor tags after the <nd> list). The five single-valued
// tags are required exactly once per way. Unknown elements and unknown tag
// keys are errors (a misspelt "sucessor" must not silently drop a link);
// extra attributes are ignored. Every error is "<file>:<line>: <problem>";
// pugixml reports byte offsets, which are converted to 1-based lines.
//
// VectorMap::city travels in an optional city="..." attribute of the root
// (argoverse-api's ElementTree reader ignores it); without it the city comes
// from an Argoverse file name, pruned_argoverse_<CITY>_<id>_vector_map.xml.
#include "io/vector_map_xml.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <string_view>
#include <system_error>
#include <unordered_map>

#include <pugixml.hpp>

#include "io/atomic_file.h"
#include "io/coordinate_range.h"
#include "io/csv_text.h"
#include "io/echo_text.h"
#include "io/vector_map.h"
#include "io/xml_text.h"

namespace ssli::io {
namespace {

constexpr std::string_view kRootName = "ArgoverseVectorMap";

bool ParseInt64(std::string_view text, int64_t* value) {
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end && !text.empty();
}

bool ParseFiniteDouble(std::string_view text, double* value) {
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, *value, std::chars_format::general);
  return ec == std::errc() && ptr == end && !text.empty() && std::isfinite(*value);
}

// Argoverse files are written by Python: booleans are "True" / "False".
bool ParsePythonBool(std::string_view text, bool* value) {
  if (text != "True" && text != "False") return false;
  *value = text == "True";
  return true;
}

bool ParseTurnDirection(std::string_view text, TurnDirection* turn) {
  for (TurnDirection t : {TurnDirection::kNone, TurnDirection::kLeft, TurnDirection::kRight}) {
    if (text == TurnDirectionName(t)) {
      *turn = t;
      return true;
    }
  }
  return false;
}

// "pruned_argoverse_PIT_10314_vector_map.xml" -> "PIT"; "" if not that form.
std::string CityFromFileName(const std::string& path) {
  constexpr std::string_view kPrefix = "pruned_argoverse_";
  const size_t slash = path.find_last_of('/');
  std::string_view name(path);
  if (slash != std::string::npos) name.remove_prefix(slash + 1);
  if (name.substr(0, kPrefix.size()) != kPrefix) return "";
  name.remove_prefix(kPrefix.size());
  const size_t underscore = name.find('_');
  if (underscore == std::string_view::npos || underscore == 0) return "";
  return std::string(name.substr(0, underscore));
}

// A lane reference waiting for all lanes to be known.
struct LaneReference {
  int64_t from_lane;
  const char* kind;  // "predecessor", "successor", "l_neighbor_id", "r_neighbor_id"
  int64_t id;
  pugi::xml_node where;
};

class VectorMapXmlReader {
 public:
  VectorMapXmlReader(const std::string& path, const std::string& contents)
      : path_(path), contents_(contents) {}

  bool Read(VectorMap* map, std::string* error) {
    error_ = error;
    pugi::xml_document doc;
    const pugi::xml_parse_result parsed = doc.load_buffer(contents_.data(), contents_.size(),
                                                          pugi::parse_default, pugi::encoding_utf8);
    if (!parsed) {
      return FailAtOffset(parsed.offset,
                          std::string("not well-formed XML: ") + parsed.description());
    }
    const pugi::xml_node root = doc.document_element();
    if (std::string_view(root.name()) != kRootName) {
      return Fail(root, "root element is <" + EscapedExcerpt(root.name()) + ">, expected <" +
                            std::string(kRootName) + ">");
    }
    VectorMap result;
    const pugi::xml_attribute city = root.attribute("city");
    result.city = city ? city.value() : CityFromFileName(path_);

    for (pugi::xml_node child : root.children()) {
      if (child.type() != pugi::node_element)
        return Fail(child, "unexpected text in <" + std::string(kRootName) + ">");
      const std::string_view name = child.name();
      if (name == "node") {
        if (!ReadNode(child)) return false;
      } else if (name != "way") {
        return Fail(child, "unexpected element <" + EscapedExcerpt(name) + ">");
      }
    }
    std::vector<Lane> lanes;
    std::unordered_map<int64_t, pugi::xml_node> lane_element_of_id;
    std::vector<LaneReference> references;
    for (pugi::xml_node way : root.children("way")) {
      Lane lane;
      if (!ReadWay(way, &lane, &references)) return false;
      auto [it, inserted] = lane_element_of_id.emplace(lane.id, way);
      if (!inserted) {
        return Fail(way, "duplicate lane_id " + std::to_string(lane.id) +
                             " (first defined at line " + std::to_string(LineOf(it->second)) + ")");
      }
      lanes.push_back(std::move(lane));
    }
    for (const LaneReference& ref : references) {
      if (!lane_element_of_id.count(ref.id)) {
        return Fail(ref.where, "lane " + std::to_string(ref.from_lane) + ": " + ref.kind + " " +
                                   std::to_string(ref.id) +
                                   " names no lane in this map (dangling lane reference)");
      }
    }
    for (Lane& lane : lanes) result.AddLane(std::move(lane));
    *map = std::move(result);
    return true;
  }

 private:
  struct NodeRecord {
    Eigen::Vector2d position;
    pugi::xml_node element;
  };

  int LineOfOffset(ptrdiff_t offset) const {
    offset = std::clamp<ptrdiff_t>(offset, 0, static_cast<ptrdiff_t>(contents_.size()));
    return 1 + static_cast<int>(std::count(contents_.begin(), contents_.begin() + offset, '\n'));
  }
  int LineOf(const pugi::xml_node& node) const { return LineOfOffset(node.offset_debug()); }

  bool FailAtOffset(ptrdiff_t offset, const std::string& problem) {
    *error_ = path_ + ":" + std::to_string(LineOfOffset(offset)) + ": " + problem;
    return false;
  }
  bool Fail(const pugi::xml_node& where, const std::string& problem) {
    return FailAtOffset(where.offset_debug(), problem);
  }

  static std::string ElementName(const pugi::xml_node& element) {
    std::string name = "<";
    name += EscapedExcerpt(element.name());
    name += ">";
    return name;
  }

  // Fetches a required attribute of `element`.
  bool Attribute(const pugi::xml_node& element, const char* name, std::string_view* value) {
    const pugi::xml_attribute attr = element.attribute(name);
    if (!attr) {
      return Fail(element, ElementName(element) + " is missing attribute " + name);
    }
    *value = attr.value();
    return true;
  }
  bool IntAttribute(const pugi::xml_node& element, const char* name, int64_t* value) {
    std::string_view text;
    if (!Attribute(element, name, &text)) return false;
    if (!ParseInt64(text, value)) {
      return Fail(element, ElementName(element) + " attribute " + name + "=\"" +
                               EscapedExcerpt(text) + "\" is not a 64-bit integer");
    }
    return true;
  }
  bool DoubleAttribute(const pugi::xml_node& element, const char* name, double* value) {
    std::string_view text;
    if (!Attribute(element, name, &text)) return false;
    if (!ParseFiniteDouble(text, value)) {
      return Fail(element, ElementName(element) + " attribute " + name + "=\"" +
                               EscapedExcerpt(text) + "\" is not a finite number");
    }
    return true;
  }

  bool ReadNode(const pugi::xml_node& element) {
    int64_t id = 0;
    NodeRecord node{Eigen::Vector2d::Zero(), element};
    if (!IntAttribute(element, "id", &id) || !DoubleAttribute(element, "x", &node.position.x()) ||
        !DoubleAttribute(element, "y", &node.position.y())) {
      return false;
    }
    if (!(node.position.cwiseAbs().maxCoeff() <= kMaxAbsCoordinate)) {
      std::string problem = "node " + std::to_string(id) + " position (";
      AppendShortestDouble(node.position.x(), &problem);
      problem += ", ";
      AppendShortestDouble(node.position.y(), &problem);
      problem += ") is outside the accepted range [-";
      AppendShortestDouble(kMaxAbsCoordinate, &problem);
      problem += ", ";
      AppendShortestDouble(kMaxAbsCoordinate, &problem);
      return Fail(element, problem + "] m");
    }
    if (element.attribute("height")) {  // optional, not part of the 2-D lane model
      double height = 0.0;
      if (!DoubleAttribute(element, "height", &height)) return false;
    }
    auto [it, inserted] = nodes_.emplace(id, node);
    if (!inserted) {
      return Fail(element, "duplicate node id " + std::to_string(id) + " (first defined at line " +
                               std::to_string(LineOf(it->second.element)) + ")");
    }
    return true;
  }

  bool ReadWay(const pugi::xml_node& way, Lane* lane, std::vector<LaneReference>* references) {
    if (!IntAttribute(way, "lane_id", &lane->id)) return false;
    const std::string lane_name = "lane " + std::to_string(lane->id);
    // Single-valued tags seen so far, to require each exactly once.
    std::unordered_map<std::string_view, pugi::xml_node> seen;
    for (pugi::xml_node child : way.children()) {
      if (child.type() != pugi::node_element) return Fail(child, lane_name + ": unexpected text");
      const std::string_view name = child.name();
      if (name == "nd") {
        int64_t ref = 0;
        if (!IntAttribute(child, "ref", &ref)) return false;
        auto it = nodes_.find(ref);
        if (it == nodes_.end()) {
          return Fail(child, lane_name + ": nd ref=" + std::to_string(ref) +
                                 " names no <node> (dangling node reference)");
        }
        lane->centerline.push_back(it->second.position);
        continue;
      }
      if (name != "tag")
        return Fail(child, lane_name + ": unexpected element <" + EscapedExcerpt(name) + ">");
      std::string_view key, value;
      if (!Attribute(child, "k", &key) || !Attribute(child, "v", &value)) return false;
      if (key == "predecessor" || key == "successor") {
        int64_t id = 0;
        if (!ParseInt64(value, &id)) {
          return Fail(child, lane_name + ": " + EscapedExcerpt(key) + " v=\"" +
                                 EscapedExcerpt(value) + "\" is not a 64-bit integer lane id");
        }
        (key == "predecessor" ? lane->predecessors : lane->successors).push_back(id);
        references->push_back(
            {lane->id, key == "predecessor" ? "predecessor" : "successor", id, child});
        continue;
      }
      if (!ReadSingleValuedTag(child, key, value, lane_name, lane, references)) return false;
      auto [it, inserted] = seen.emplace(key, child);
      if (!inserted) {
        return Fail(child, lane_name + ": tag " + EscapedExcerpt(key) +
                               " given twice (first at line " + std::to_string(LineOf(it->second)) +
                               ")");
      }
    }
    for (const char* required : {"has_traffic_control", "turn_direction", "is_intersection",
                                 "l_neighbor_id", "r_neighbor_id"}) {
      if (!seen.count(required)) {
        return Fail(way, lane_name + ": missing tag k=\"" + required + "\"");
      }
    }
    if (lane->centerline.size() < 2) {
      return Fail(way, lane_name + " has " + std::to_string(lane->centerline.size()) +
                           " centerline point(s); a lane needs at least 2");
    }
    return true;
  }

  bool ReadSingleValuedTag(const pugi::xml_node& tag, std::string_view key, std::string_view value,
                           const std::string& lane_name, Lane* lane,
                           std::vector<LaneReference>* references) {
    auto bad_value = [&](const std::string& expected) {
      return Fail(tag, lane_name + ": tag " + EscapedExcerpt(key) + " v=\"" +
                           EscapedExcerpt(value) + "\" is not " + expected);
    };
    if (key == "has_traffic_control") {
      if (!ParsePythonBool(value, &lane->has_traffic_control)) return bad_value("True or False");
    } else if (key == "is_intersection") {
      if (!ParsePythonBool(value, &lane->is_intersection)) return bad_value("True or False");
    } else if (key == "turn_direction") {
      if (!ParseTurnDirection(value, &lane->turn_direction)) {
        return bad_value("LEFT, RIGHT or NONE");
      }
    } else if (key == "l_neighbor_id" || key == "r_neighbor_id") {
      const bool left = key == "l_neighbor_id";
      std::optional<int64_t>& neighbor = left ? lane->l_neighbor_id : lane->r_neighbor_id;
      if (value == "None") {
        neighbor.reset();
      } else {
        int64_t id = 0;
        if (!ParseInt64(value, &id)) return bad_value("a 64-bit integer lane id or None");
        neighbor = id;
        references->push_back({lane->id, left ? "l_neighbor_id" : "r_neighbor_id", id, tag});
      }
    } else {
      return Fail(tag, lane_name + ": unknown tag k=\"" + EscapedExcerpt(key) + "\"");
    }
    return true;
  }

  const std::string& path_;
  const std::string& contents_;
  std::string* error_ = nullptr;
  std::unordered_map<int64_t, NodeRecord> nodes_;
};

void AppendDouble(double value, std::string* out) {
  char buffer[32];
  auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);  // shortest round-trip
  out->append(buffer, ptr);
}

void AppendTag(const char* key, std::string_view value, std::string* out) {
  *out += "    <tag k=\"";
  *out += key;
  *out += "\" v=\"";
  *out += value;
  *out += "\" />\n";
}

std::string NeighborText(const std::optional<int64_t>& id) {
  return id ? std::to_string(*id) : "None";
}

}  // namespace

bool ReadVectorMapXml(const std::string& path, VectorMap* map, std::string* error) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    *error = path + ": cannot open: is a directory";
    return false;
  }
  std::string contents;
  if (!ReadFileToString(path, &contents, error)) return false;
  return ParseVectorMapXml(contents, path, map, error);
}

bool ParseVectorMapXml(const std::string& contents, const std::string& display_path, VectorMap* map,
                       std::string* error) {
  return VectorMapXmlReader(display_path, contents).Read(map, error);
}

bool WriteVectorMapXml(const VectorMap& map, const std::string& path, std::string* error) {
  // Refuse to write a file ReadVectorMapXml would reject.
  for (const Lane& lane : map.lanes()) {
    auto check = [&](const char* kind, int64_t id) {
      if (map.IndexOf(id) >= 0) return true;
      *error = path + ": lane " + std::to_string(lane.id) + ": " + kind + " " + std::to_string(id) +
               " names no lane in the map";
      return false;
    };
    for (int64_t id : lane.predecessors)
      if (!check("predecessor", id)) return false;
    for (int64_t id : lane.successors)
      if (!check("successor", id)) return false;
    if (lane.l_neighbor_id && !check("l_neighbor_id", *lane.l_neighbor_id)) return false;
    if (lane.r_neighbor_id && !check("r_neighbor_id", *lane.r_neighbor_id)) return false;
  }

  std::string out;
  out.reserve(128 * map.NumLanes() + 64);
  out += "<";
  out += kRootName;
  if (!map.city.empty()) {
    out += " city=\"";
    AppendXmlEscaped(map.city, &out);
    out += "\"";
  }
  out += ">\n";
  int64_t node_id = 0;
  for (const Lane& lane : map.lanes()) {
    for (const Eigen::Vector2d& p : lane.centerline) {
      out += "  <node id=\"" + std::to_string(node_id++) + "\" x=\"";
      AppendDouble(p.x(), &out);
      out += "\" y=\"";
      AppendDouble(p.y(), &out);
      out += "\" />\n";
    }
  }
  node_id = 0;
  for (const Lane& lane : map.lanes()) {
    out += "  <way lane_id=\"" + std::to_string(lane.id) + "\">\n";
    AppendTag("has_traffic_control", lane.has_traffic_control ? "True" : "False", &out);
    AppendTag("turn_direction", TurnDirectionName(lane.turn_direction), &out);
    AppendTag("is_intersection", lane.is_intersection ? "True" : "False", &out);
    AppendTag("l_neighbor_id", NeighborText(lane.l_neighbor_id), &out);
    AppendTag("r_neighbor_id", NeighborText(lane.r_neighbor_id), &out);
    for (size_t i = 0; i < lane.centerline.size(); ++i) {
      out += "    <nd ref=\"" + std::to_string(node_id++) + "\" />\n";
    }
    for (int64_t id : lane.predecessors) AppendTag("predecessor", std::to_string(id), &out);
    for (int64_t id : lane.successors) AppendTag("successor", std::to_string(id), &out);
    out += "  </way>\n";
  }
  out += "</";
  out += kRootName;
  out += ">\n";
  return WriteFileAtomically(path, out, error);
}

}  // namespace ssli::io
