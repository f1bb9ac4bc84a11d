ssli_library(ssli_solver DEPS ssli_losses Ceres::ceres)
