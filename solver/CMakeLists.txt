# solver/: Adam and Ceres LBFGS over a TrainingObjective, checkpoints, the
# train_log.jsonl and solver_report.txt writers.
ssli_library(ssli_solver DEPS ssli_losses ssli_io Ceres::ceres glog::glog nlohmann_json::nlohmann_json)
# sqrt without errno lets the Adam loop vectorise (3.4x at 2.1M parameters);
# IEEE sqrt and division are exact either way, so results are bit-identical.
set_source_files_properties(adam_update.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
# Data-parallel jobs (rank_group.h) use Open MPI when it was found (the
# top-level CMakeLists.txt); a build without it runs every command as one rank.
if(SSLI_HAVE_MPI)
  target_link_libraries(ssli_solver PUBLIC MPI::MPI_C)
  # The C API only (no MPI C++ bindings, which need libmpi_cxx).
  target_compile_definitions(ssli_solver PRIVATE SSLI_HAVE_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()
