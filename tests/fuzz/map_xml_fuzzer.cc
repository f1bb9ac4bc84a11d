// libFuzzer target: the Argoverse vector-map XML reader (io/vector_map.h)
// and, for every map it accepts, the spatial index. Checked beyond "no
// crash, no sanitizer report": a rejected map has a message, an accepted
// one has only in-range, finite centerline points.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/coordinate_range.h"
#include "io/vector_map_xml.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ssli::io::VectorMap map;
  std::string error;
  if (!ssli::io::ParseVectorMapXml(text, "fuzz.xml", &map, &error)) {
    if (error.empty()) std::abort();
    return 0;
  }
  for (const ssli::io::Lane& lane : map.lanes()) {
    for (const Eigen::Vector2d& p : lane.centerline) {
      if (!(p.cwiseAbs().maxCoeff() <= ssli::io::kMaxAbsCoordinate)) std::abort();
    }
  }
  map.BuildIndex();
  return 0;
}
