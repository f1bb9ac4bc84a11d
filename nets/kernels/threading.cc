// Thread count of the nets kernels (kernels.h).
#include <omp.h>

#include <Eigen/Core>

#include "nets/kernels/kernels.h"

namespace ssli::nets::kernels {

// oneDNN reads omp_get_max_threads() at each call (OpenMP runtime build).
void SetNumThreads(int threads) {
  if (threads < 1) threads = 1;
  omp_set_num_threads(threads);
  Eigen::setNbThreads(threads);
}

int NumThreads() { return omp_get_max_threads(); }

}  // namespace ssli::nets::kernels
