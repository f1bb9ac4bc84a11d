ssli_library(ssli_io DEPS ZLIB::ZLIB Eigen3::Eigen Ceres::ceres glog::glog pugixml::pugixml nlohmann_json::nlohmann_json Threads::Threads)
# io/av2_scenario.cc runs this hyparquet-based reader (npm ci in tools/av2).
target_compile_definitions(ssli_io PRIVATE
  SSLI_AV2_READER_SCRIPT="${PROJECT_SOURCE_DIR}/tools/av2/scenario_rows.mjs")
