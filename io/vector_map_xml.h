// The Argoverse vector-map XML reader for text already in memory (fuzzing,
// tests); ReadVectorMapXml (io/vector_map.h) reads a file through it.
#pragma once

#include <string>

#include "io/vector_map.h"

namespace ssli::io {

// Same contract as ReadVectorMapXml; `display_path` names the text in
// messages (and gives the city when the root has none).
bool ParseVectorMapXml(const std::string& contents, const std::string& display_path, VectorMap* map,
                       std::string* error);

}  // namespace ssli::io
