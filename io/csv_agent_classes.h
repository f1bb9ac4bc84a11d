// The "<stem>.classes" side file that carries Track::agent_class next to an
// Argoverse CSV (see io/argoverse_csv.h; Argoverse v1.1 itself has no
// classes, so the CSV stays the plain 6-column format).
//
// Format: one line "TRACK_ID,CLASS" per listed track, CLASS a name produced
// by AgentClassName ("car", "truck", ...); an optional first line that is
// exactly the header "TRACK_ID,CLASS"; blank lines, CRLF and a missing final
// newline are tolerated. Tracks not listed keep kUnknown. A track id not in
// the scene, an unknown class name, a wrong field count or a track listed
// twice is an error "<classes path>:<line>: <problem>".
//
//   bool found = false;
//   if (!ssli::io::ReadAgentClassFile(ssli::io::AgentClassFilePath(csv), &scene, &found, &error))
//   ...
#pragma once

#include <string>

#include "io/scene.h"

namespace ssli::io {

// "dir/2645.csv" -> "dir/2645.classes" (the stem is everything before the
// last extension).
std::string AgentClassFilePath(const std::string& csv_path);

// Applies the side file text to *scene (its tracks must already be read).
// On failure returns false with the message in *error; *scene may then have
// some classes set (callers parse into a scratch scene).
bool ParseAgentClassText(const std::string& text, const std::string& display_path, Scene* scene,
                         std::string* error);

// Reads and applies `path` if it exists (*found = true); a missing file is
// not an error (*found = false, *scene untouched). An existing but
// unreadable file (e.g. a directory) is an error.
bool ReadAgentClassFile(const std::string& path, Scene* scene, bool* found, std::string* error);

// The side file text for `scene`: the header, then one line per track whose
// class is known, in track order. Empty if no track has a known class.
std::string FormatAgentClassFile(const Scene& scene);

}  // namespace ssli::io
