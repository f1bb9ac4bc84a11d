// Streaming reader of SUMO floating-car-data (FCD) XML, one timestep at a time.
//
// FCD files are large (~1 GB per 2000 scenes), so they are never loaded
// whole. SUMO writes one element per line, which this reader relies on:
//
//   <timestep time="12.30">
//       <vehicle id="car7" x="105.20" y="33.10" angle="90.00" type="car" speed="13.20"
//                lane="A0B0_1"/>
//       <person id="ped3" x="98.00" y="40.50" angle="180.00" speed="1.30"/>
//   </timestep>
//
// Lines that are not <timestep>, </timestep>, <vehicle .../> or <person .../>
// (the XML declaration, the configuration comment, <fcd-export>) are skipped.
// Object ids, vehicle types and lane ids are interned to small integers, so
// a step costs no string allocation once every name has been seen.
//
//   std::ifstream in(path);
//   ssli::tools::FcdReader reader(&in, path);
//   ssli::tools::FcdStep step;
//   std::string error;
//   while (reader.Next(&step, &error)) { ... }
//   if (!error.empty()) LOG(ERROR) << error;
#pragma once

#include <istream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace ssli::tools {

// One <vehicle/> or <person/> line. x, y are SUMO's position: the *front
// bumper* for vehicles. angle is SUMO's heading in degrees, clockwise from
// north (+y), so the direction vector is (sin a, cos a).
struct FcdObject {
  int object = -1;  // interned id (FcdReader::ObjectName)
  int type = -1;    // interned vType id; persons without a type attribute: -1
  int lane = -1;    // interned lane id; -1 when the line has none
  bool is_person = false;
  double x = 0.0;
  double y = 0.0;
  double angle = 0.0;  // degrees, clockwise from north
  double speed = 0.0;  // m/s
  long line = 0;       // line of the record in the file (for messages)
};

struct FcdStep {
  double time = 0.0;               // seconds, from the time attribute
  std::vector<FcdObject> objects;  // file order
};

// Splits "A0B0_2" into its edge "A0B0" and lane index 2; internal lanes keep
// their leading ':' in the edge. False if there is no "_<digits>" suffix.
bool SplitLaneId(std::string_view lane_id, std::string_view* edge, int* index);

class FcdReader {
 public:
  // `in` must outlive the reader; `display_path` names it in errors.
  FcdReader(std::istream* in, std::string display_path);

  // Reads the next complete timestep. Returns false at the end of the input
  // (error cleared) or on malformed input (error = "<path>:<line>: <problem>").
  // A timestep whose time is not greater than the previous one is an error.
  bool Next(FcdStep* step, std::string* error);

  const std::string& path() const { return path_; }
  long line_number() const { return line_number_; }  // last line read
  int NumObjects() const { return static_cast<int>(object_names_.size()); }
  const std::string& ObjectName(int object) const { return object_names_[object]; }
  const std::string& TypeName(int type) const { return type_names_[type]; }
  const std::string& LaneName(int lane) const { return lane_names_[lane]; }
  int NumTypes() const { return static_cast<int>(type_names_.size()); }
  int NumLanes() const { return static_cast<int>(lane_names_.size()); }

 private:
  struct Interner {
    struct Hash {
      using is_transparent = void;
      size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
    };
    std::unordered_map<std::string, int, Hash, std::equal_to<>> ids;
  };
  int Intern(std::string_view name, Interner* interner, std::vector<std::string>* names);
  bool ParseObjectLine(std::string_view line, bool is_person, FcdObject* object,
                       std::string* problem);
  std::string Where() const;

  std::istream* in_;
  std::string path_;
  long line_number_ = 0;
  std::string line_;
  bool have_previous_time_ = false;
  double previous_time_ = 0.0;
  Interner objects_, types_, lanes_;
  std::vector<std::string> object_names_, type_names_, lane_names_;
};

}  // namespace ssli::tools
