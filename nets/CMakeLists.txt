ssli_library(ssli_nets DEPS ssli_io glog::glog Eigen3::Eigen)
