ssli_library(ssli_io DEPS ZLIB::ZLIB Eigen3::Eigen Ceres::ceres glog::glog pugixml::pugixml nlohmann_json::nlohmann_json Threads::Threads)
