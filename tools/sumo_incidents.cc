#include "tools/sumo_incidents.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>

namespace ssli::tools {
namespace {

// The value of name="..." in an XML line, or false.
bool AttributeValue(const std::string& line, const std::string& name, std::string* value) {
  const std::string key = " " + name + "=\"";
  const size_t at = line.find(key);
  if (at == std::string::npos) return false;
  const size_t begin = at + key.size();
  const size_t end = line.find('"', begin);
  if (end == std::string::npos) return false;
  *value = line.substr(begin, end - begin);
  return true;
}

bool ParseNumber(const std::string& text, double* value) {
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end && std::isfinite(*value);
}

// The number after "time=" in a log line (SUMO ends it with '.' or ',').
bool LogTime(const std::string& line, double* time) {
  const size_t at = line.rfind("time=");
  if (at == std::string::npos) return false;
  const char* begin = line.data() + at + 5;
  const char* end = line.data() + line.size();
  auto [ptr, ec] = std::from_chars(begin, end, *time);
  return ec == std::errc() && ptr != begin && std::isfinite(*time);
}

// The text between the first pair of single quotes at or after `from`.
bool QuotedAfter(const std::string& line, size_t from, std::string* value) {
  const size_t open = line.find('\'', from);
  if (open == std::string::npos) return false;
  const size_t close = line.find('\'', open + 1);
  if (close == std::string::npos) return false;
  *value = line.substr(open + 1, close - open - 1);
  return !value->empty();
}

}  // namespace

const char* IncidentKindName(IncidentKind kind) {
  return kind == IncidentKind::kCollision ? "collision" : "teleport";
}

void IncidentLog::Add(const std::string& object, IncidentKind kind, double time) {
  std::vector<Incident>& list = by_object_[object];
  Incident incident{kind, time};
  auto at = std::upper_bound(list.begin(), list.end(), time,
                             [](double t, const Incident& i) { return t < i.time; });
  list.insert(at, incident);
}

const Incident* IncidentLog::Find(const std::string& object, double begin, double end) const {
  auto it = by_object_.find(object);
  if (it == by_object_.end()) return nullptr;
  const std::vector<Incident>& list = it->second;
  auto at = std::lower_bound(list.begin(), list.end(), begin,
                             [](const Incident& i, double t) { return i.time < t; });
  if (at == list.end() || at->time > end) return nullptr;
  return &*at;
}

int IncidentLog::NumIncidents(IncidentKind kind) const {
  int n = 0;
  for (const auto& [object, list] : by_object_)
    for (const Incident& i : list) n += i.kind == kind;
  return n;
}

int IncidentLog::NumObjects(IncidentKind kind) const {
  int n = 0;
  for (const auto& [object, list] : by_object_) {
    n += std::any_of(list.begin(), list.end(), [&](const Incident& i) { return i.kind == kind; });
  }
  return n;
}

bool ParseCollisionLine(const std::string& line, std::vector<std::string>* objects, double* time) {
  if (line.find("<collision ") == std::string::npos) return false;
  std::string time_text, collider, victim;
  if (!AttributeValue(line, "time", &time_text) || !ParseNumber(time_text, time)) return false;
  if (!AttributeValue(line, "collider", &collider) || !AttributeValue(line, "victim", &victim)) {
    return false;
  }
  objects->assign({collider, victim});
  return true;
}

bool ParseTeleportLine(const std::string& line, std::string* object, double* time) {
  size_t at = line.find("Teleporting vehicle");
  if (at == std::string::npos) at = line.find("Teleporting person");
  if (at == std::string::npos) {
    const size_t ends = line.find("' ends teleporting");
    if (ends == std::string::npos) return false;
    const size_t open = line.rfind('\'', ends - 1);
    if (open == std::string::npos) return false;
    *object = line.substr(open + 1, ends - open - 1);
    return !object->empty() && LogTime(line, time);
  }
  return QuotedAfter(line, at, object) && LogTime(line, time);
}

bool ReadCollisionOutput(const std::string& path, IncidentLog* log, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open collision output";
    return false;
  }
  std::string line;
  std::vector<std::string> objects;
  double time = 0.0;
  long line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find("<collision ") == std::string::npos) continue;
    if (!ParseCollisionLine(line, &objects, &time)) {
      *error = path + ":" + std::to_string(line_number) +
               ": <collision> needs time, collider and victim attributes";
      return false;
    }
    for (const std::string& object : objects) log->Add(object, IncidentKind::kCollision, time);
  }
  return true;
}

bool ReadTeleportWarnings(const std::string& path, IncidentLog* log, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open SUMO log";
    return false;
  }
  std::string line, object;
  double time = 0.0;
  while (std::getline(in, line)) {
    if (line.find("eleport") == std::string::npos) continue;
    if (ParseTeleportLine(line, &object, &time)) log->Add(object, IncidentKind::kTeleport, time);
  }
  return true;
}

}  // namespace ssli::tools
