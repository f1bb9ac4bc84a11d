// What a dataset cache records of how it was made: its metadata JSON
// (io/dataset_cache.h), an object whose first keys are the frame mode and the
// `--map` argument. Labelled caches (interact/dataset_labeling.h) append their
// keys, caches of another horizon append "horizon" (io/cache_horizon.h). One
// writer for every command, so that a map path with quotes, backslashes or
// invalid UTF-8 still gives valid JSON.
//
//   nlohmann::ordered_json meta = ssli::io::CacheMetadata(FrameMode::kRobust, "maps/");
//   meta["labels"] = 1;
//   options.metadata_json = ssli::io::MetadataText(meta);
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "io/preprocess.h"

namespace ssli::io {

// {"frame": FrameModeName(frame_mode), "map": map}, keys in that order (the
// order of every cache written before this function).
nlohmann::ordered_json CacheMetadata(FrameMode frame_mode, const std::string& map);

// The metadata as compact JSON text; bytes that are not UTF-8 become U+FFFD.
std::string MetadataText(const nlohmann::ordered_json& metadata);

}  // namespace ssli::io
