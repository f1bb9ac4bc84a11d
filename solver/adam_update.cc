#include "solver/adam_update.h"

#include <cmath>

#include <glog/logging.h>

namespace ssli::solver {

void AdamUpdate(const AdamStepConstants& c, int64_t step, int64_t n, const float* gradient,
                float* first_moment, float* second_moment, float* parameters) {
  CHECK_GE(step, 1);
  // The bias corrections in double, as PyTorch computes them in Python floats.
  const double correction1 = 1.0 - std::pow(c.beta1, static_cast<double>(step));
  const double correction2 = 1.0 - std::pow(c.beta2, static_cast<double>(step));
  const float step_size = static_cast<float>(c.learning_rate / correction1);
  const float correction2_sqrt = static_cast<float>(std::sqrt(correction2));
  const float beta1 = static_cast<float>(c.beta1), beta2 = static_cast<float>(c.beta2);
  const float one_minus_beta1 = static_cast<float>(1.0 - c.beta1);
  const float one_minus_beta2 = static_cast<float>(1.0 - c.beta2);
  const float epsilon = static_cast<float>(c.epsilon);
  for (int64_t i = 0; i < n; ++i) {
    const float g = gradient[i];
    const float m = beta1 * first_moment[i] + one_minus_beta1 * g;
    const float v = beta2 * second_moment[i] + one_minus_beta2 * g * g;
    first_moment[i] = m;
    second_moment[i] = v;
    parameters[i] -= step_size * (m / (std::sqrt(v) / correction2_sqrt + epsilon));
  }
}

}  // namespace ssli::solver
