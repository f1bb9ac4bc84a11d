# solver/: Adam and Ceres LBFGS over a TrainingObjective, checkpoints, the
# train_log.jsonl and solver_report.txt writers.
ssli_library(ssli_solver DEPS ssli_losses ssli_io Ceres::ceres glog::glog nlohmann_json::nlohmann_json)
# sqrt without errno lets the Adam loop vectorise (3.4x at 2.1M parameters);
# IEEE sqrt and division are exact either way, so results are bit-identical.
set_source_files_properties(adam_update.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
