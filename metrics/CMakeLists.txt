find_package(HDF5 REQUIRED COMPONENTS C)
ssli_library(ssli_metrics DEPS ssli_io ssli_interact fcl nlohmann_json::nlohmann_json glog::glog
             HDF5::HDF5)
