#include "io/cache_metadata.h"

namespace ssli::io {

nlohmann::ordered_json CacheMetadata(FrameMode frame_mode, const std::string& map) {
  nlohmann::ordered_json metadata;
  metadata["frame"] = FrameModeName(frame_mode);
  metadata["map"] = map;
  return metadata;
}

std::string MetadataText(const nlohmann::ordered_json& metadata) {
  return metadata.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace ssli::io
