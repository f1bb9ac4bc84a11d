// Thread count and build description of the nets kernels (kernels.h).
#include <omp.h>

#include <Eigen/Core>

#include "nets/kernels/kernels.h"

namespace ssli::nets::kernels {

void SetNumThreads(int threads) {
  if (threads < 1) threads = 1;
  omp_set_num_threads(threads);
  Eigen::setNbThreads(threads);
}

int NumThreads() { return omp_get_max_threads(); }

const char* BuildDescription() {
  return ""
#if defined(__AVX512F__)
         "AVX512F "
#endif
#if defined(__AVX2__)
         "AVX2 "
#endif
#if defined(__FMA__)
         "FMA "
#endif
#if !defined(__AVX2__)
         "SSE2 "
#endif
         "Eigen " EIGEN_MAKESTRING(EIGEN_WORLD_VERSION) "." EIGEN_MAKESTRING(
             EIGEN_MAJOR_VERSION) "." EIGEN_MAKESTRING(EIGEN_MINOR_VERSION) ", OpenMP";
}

}  // namespace ssli::nets::kernels
