# solver/: Adam and Ceres LBFGS over a TrainingObjective, checkpoints, the
# train_log.jsonl and solver_report.txt writers.
ssli_library(ssli_solver DEPS ssli_losses ssli_io Ceres::ceres glog::glog nlohmann_json::nlohmann_json)
# sqrt without errno lets the Adam loop vectorise (3.4x at 2.1M parameters);
# IEEE sqrt and division are exact either way, so results are bit-identical.
set_source_files_properties(adam_update.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
# Data-parallel jobs (rank_group.h) use Open MPI when it was found (the
# top-level CMakeLists.txt); a build without it runs every command as one rank.
# Only rank_group.cc sees MPI (headers, definitions): every other object's
# compile line is the same with or without MPI, so a second build without
# it (tests/mpi/no_mpi_build_test.sh) is served by ccache.
if(SSLI_HAVE_MPI)
  target_link_libraries(ssli_solver PRIVATE $<LINK_ONLY:MPI::MPI_C>)
  get_target_property(mpi_include_dirs MPI::MPI_C INTERFACE_INCLUDE_DIRECTORIES)
  # The C API only (no MPI C++ bindings, which need libmpi_cxx).
  set_source_files_properties(rank_group.cc PROPERTIES
    INCLUDE_DIRECTORIES "${mpi_include_dirs}"
    COMPILE_DEFINITIONS "SSLI_HAVE_MPI;OMPI_SKIP_MPICXX;MPICH_SKIP_MPICXX")
endif()
