#include "tools/fcd_reader.h"

#include <charconv>
#include <cmath>

namespace ssli::tools {
namespace {

std::string_view Trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

bool StartsWith(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && s.compare(0, prefix.size(), prefix) == 0;
}

// Calls fn(name, value) for each name="value" pair after the element name.
// False (with *problem) on a malformed pair.
template <typename Fn>
bool ForEachAttribute(std::string_view tag, Fn fn, std::string* problem) {
  size_t i = tag.find_first_of(" \t");
  if (i == std::string_view::npos) return true;
  while (true) {
    while (i < tag.size() && (tag[i] == ' ' || tag[i] == '\t')) ++i;
    if (i >= tag.size() || tag[i] == '/' || tag[i] == '>') return true;
    const size_t eq = tag.find('=', i);
    if (eq == std::string_view::npos || eq + 1 >= tag.size() || tag[eq + 1] != '"') {
      *problem = "malformed attribute near '" + std::string(tag.substr(i, 20)) + "'";
      return false;
    }
    const size_t close = tag.find('"', eq + 2);
    if (close == std::string_view::npos) {
      *problem = "unterminated attribute value";
      return false;
    }
    fn(Trim(tag.substr(i, eq - i)), tag.substr(eq + 2, close - eq - 2));
    i = close + 1;
  }
}

bool ParseDouble(std::string_view text, double* value) {
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end && std::isfinite(*value);
}

}  // namespace

bool SplitLaneId(std::string_view lane_id, std::string_view* edge, int* index) {
  const size_t underscore = lane_id.rfind('_');
  if (underscore == std::string_view::npos || underscore + 1 >= lane_id.size()) return false;
  int value = 0;
  const char* begin = lane_id.data() + underscore + 1;
  const char* end = lane_id.data() + lane_id.size();
  auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end) return false;
  *edge = lane_id.substr(0, underscore);
  *index = value;
  return true;
}

FcdReader::FcdReader(std::istream* in, std::string display_path)
    : in_(in), path_(std::move(display_path)) {}

std::string FcdReader::Where() const { return path_ + ":" + std::to_string(line_number_); }

int FcdReader::Intern(std::string_view name, Interner* interner, std::vector<std::string>* names) {
  auto it = interner->ids.find(name);
  if (it != interner->ids.end()) return it->second;
  const int id = static_cast<int>(names->size());
  names->emplace_back(name);
  interner->ids.emplace(std::string(name), id);
  return id;
}

bool FcdReader::ParseObjectLine(std::string_view line, bool is_person, FcdObject* object,
                                std::string* problem) {
  *object = FcdObject();
  object->is_person = is_person;
  object->line = line_number_;
  bool has_id = false, has_x = false, has_y = false, has_angle = false;
  std::string bad_number;
  auto on_attribute = [&](std::string_view name, std::string_view value) {
    double* target = nullptr;
    bool* seen = nullptr;
    if (name == "id") {
      object->object = Intern(value, &objects_, &object_names_);
      has_id = true;
    } else if (name == "type") {
      object->type = Intern(value, &types_, &type_names_);
    } else if (name == "lane") {
      object->lane = Intern(value, &lanes_, &lane_names_);
    } else if (name == "x") {
      target = &object->x, seen = &has_x;
    } else if (name == "y") {
      target = &object->y, seen = &has_y;
    } else if (name == "angle") {
      target = &object->angle, seen = &has_angle;
    } else if (name == "speed") {
      target = &object->speed;
    }
    if (target != nullptr) {
      if (!ParseDouble(value, target) && bad_number.empty()) {
        bad_number = std::string(name) + "=\"" + std::string(value) + "\"";
      }
      if (seen != nullptr) *seen = true;
    }
  };
  if (!ForEachAttribute(line, on_attribute, problem)) return false;
  if (!bad_number.empty()) {
    *problem = "bad number " + bad_number;
    return false;
  }
  if (!has_id || !has_x || !has_y || !has_angle) {
    *problem =
        std::string(is_person ? "<person>" : "<vehicle>") + " needs id, x, y and angle attributes";
    return false;
  }
  return true;
}

bool FcdReader::Next(FcdStep* step, std::string* error) {
  error->clear();
  step->objects.clear();
  bool in_step = false;
  std::string problem;
  while (std::getline(*in_, line_)) {
    ++line_number_;
    const std::string_view line = Trim(line_);
    if (line.empty() || line[0] != '<') continue;
    if (StartsWith(line, "<timestep ")) {
      if (in_step) {
        *error = Where() + ": <timestep> inside an unfinished timestep";
        return false;
      }
      double time = 0.0;
      bool has_time = false;
      std::string bad;
      auto on_attribute = [&](std::string_view name, std::string_view value) {
        if (name != "time") return;
        has_time = true;
        if (!ParseDouble(value, &time)) bad = std::string(value);
      };
      if (!ForEachAttribute(line, on_attribute, &problem)) {
        *error = Where() + ": " + problem;
        return false;
      }
      if (!has_time || !bad.empty()) {
        *error = Where() + ": <timestep> needs a numeric time attribute";
        return false;
      }
      if (have_previous_time_ && !(time > previous_time_)) {
        *error = Where() + ": timestep time " + std::to_string(time) +
                 " does not increase (previous " + std::to_string(previous_time_) + ")";
        return false;
      }
      have_previous_time_ = true;
      previous_time_ = time;
      step->time = time;
      // An empty step is written as <timestep time=".."/>.
      if (line.size() >= 2 && line.substr(line.size() - 2) == "/>") return true;
      in_step = true;
      continue;
    }
    if (StartsWith(line, "</timestep")) {
      if (!in_step) {
        *error = Where() + ": </timestep> without <timestep>";
        return false;
      }
      return true;
    }
    const bool is_vehicle = StartsWith(line, "<vehicle ");
    const bool is_person = StartsWith(line, "<person ");
    if (!is_vehicle && !is_person) continue;
    if (!in_step) {
      *error = Where() + ": object outside a <timestep>";
      return false;
    }
    FcdObject object;
    if (!ParseObjectLine(line, is_person, &object, &problem)) {
      *error = Where() + ": " + problem;
      return false;
    }
    step->objects.push_back(object);
  }
  if (in_step) {
    *error = Where() + ": file ends inside a <timestep> (truncated FCD output?)";
    return false;
  }
  if (in_->bad()) {
    *error = path_ + ": read error";
    return false;
  }
  return false;
}

}  // namespace ssli::tools
