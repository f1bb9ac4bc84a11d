#include "io/csv_agent_classes.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string_view>
#include <unordered_map>

#include "io/csv_text.h"
#include "io/echo_text.h"
#include "io/regular_file.h"

namespace ssli::io {
namespace {

constexpr std::string_view kHeader = "TRACK_ID,CLASS";

std::string At(const std::string& path, int line) {
  return path + ":" + std::to_string(line) + ": ";
}

std::string ClassNameList() {
  std::string names;
  for (int i = 0; i <= static_cast<int>(AgentClass::kPedestrian); ++i) {
    if (i > 0) names += ", ";
    names += AgentClassName(static_cast<AgentClass>(i));
  }
  return names;
}

}  // namespace

std::string AgentClassFilePath(const std::string& csv_path) {
  std::filesystem::path path(csv_path);
  path.replace_extension(".classes");
  return path.string();
}

bool ParseAgentClassText(const std::string& text, const std::string& display_path, Scene* scene,
                         std::string* error) {
  std::unordered_map<std::string_view, int> track_of_id;
  track_of_id.reserve(scene->tracks.size());
  for (int i = 0; i < static_cast<int>(scene->tracks.size()); ++i) {
    track_of_id.emplace(scene->tracks[i].id, i);
  }
  std::unordered_map<int, int> listed_at_line;  // track index -> line
  CsvLineScanner lines(text);
  std::string_view line;
  bool first = true;
  while (lines.Next(&line)) {
    const int line_number = lines.line_number();
    if (first && line == kHeader) {
      first = false;
      continue;
    }
    first = false;
    std::string_view fields[2];
    const int count = SplitCsvFields(line, fields, 2);
    if (count != 2) {
      *error = At(display_path, line_number) + "line has " + std::to_string(count) +
               " fields, expected 2 (TRACK_ID,CLASS)";
      return false;
    }
    const auto track = track_of_id.find(fields[0]);
    if (track == track_of_id.end()) {
      *error = At(display_path, line_number) + "track " + QuotedExcerpt(fields[0]) +
               " is not in the scene";
      return false;
    }
    AgentClass cls;
    if (!ParseAgentClass(std::string(fields[1]), &cls)) {
      *error = At(display_path, line_number) + "unknown class " + QuotedExcerpt(fields[1]) +
               " (expected one of " + ClassNameList() + ")";
      return false;
    }
    const auto [previous, inserted] = listed_at_line.emplace(track->second, line_number);
    if (!inserted) {
      *error = At(display_path, line_number) + "track " + QuotedExcerpt(fields[0]) +
               " listed twice (first at line " + std::to_string(previous->second) + ")";
      return false;
    }
    scene->tracks[track->second].agent_class = cls;
  }
  return true;
}

bool ReadAgentClassFile(const std::string& path, Scene* scene, bool* found, std::string* error) {
  *found = false;
  struct stat info;
  if (::stat(path.c_str(), &info) != 0) {
    if (errno == ENOENT) return true;
    *error = path + ": cannot stat: " + std::strerror(errno);
    return false;
  }
  *found = true;
  std::string text;
  if (ReadRegularFile(path, kMaxSceneCsvBytes, &text, error) != FileReadStatus::kOk) return false;
  return ParseAgentClassText(text, path, scene, error);
}

std::string FormatAgentClassFile(const Scene& scene) {
  std::string text;
  for (const Track& track : scene.tracks) {
    if (track.agent_class == AgentClass::kUnknown) continue;
    if (text.empty()) {
      text.append(kHeader);
      text.push_back('\n');
    }
    text.append(track.id);
    text.push_back(',');
    text.append(AgentClassName(track.agent_class));
    text.push_back('\n');
  }
  return text;
}

}  // namespace ssli::io
