#include "tests/solver/toy_objectives.h"

#include <cmath>
#include <limits>

#include "solver/shuffle_rng.h"

namespace ssli::solver::test {

LinearRegressionObjective::LinearRegressionObjective(int num_samples, uint64_t seed) {
  ShuffleRng rng(seed);
  for (int i = 0; i < num_samples; ++i) {
    std::array<double, 3> x;
    for (double& v : x) v = static_cast<double>(rng.Below(2001)) / 1000.0 - 1.0;  // [-1, 1]
    x_.push_back(x);
    y_.push_back(kWeights[0] * x[0] + kWeights[1] * x[1] + kWeights[2] * x[2] + kBias);
  }
}

bool LinearRegressionObjective::Evaluate(std::span<const int64_t> samples, const float* p,
                                         ObjectiveEvaluation* evaluation, float* gradient) {
  ++calls_;
  batches_.emplace_back(samples.begin(), samples.end());
  double loss = 0;
  double g[4] = {0, 0, 0, 0};
  for (int64_t s : samples) {
    const auto& x = x_[s];
    const double r = p[0] * x[0] + p[1] * x[1] + p[2] * x[2] + p[3] - y_[s];
    loss += 0.5 * r * r;
    for (int k = 0; k < 3; ++k) g[k] += r * x[k];
    g[3] += r;
  }
  const double n = static_cast<double>(samples.size());
  *evaluation = ObjectiveEvaluation();
  evaluation->total = loss / n;
  evaluation->terms = {loss / n};
  evaluation->times = {.data = 0.001, .forward = 0.002, .backward = 0.003};
  if (gradient != nullptr) {
    for (int k = 0; k < 4; ++k) gradient[k] = static_cast<float>(g[k] / n);
  }
  return true;
}

bool RosenbrockObjective::Evaluate(std::span<const int64_t> samples, const float* p,
                                   ObjectiveEvaluation* evaluation, float* gradient) {
  const double x = p[0], y = p[1];
  const double a = (1 - x) * (1 - x), b = 100 * (y - x * x) * (y - x * x);
  *evaluation = ObjectiveEvaluation();
  evaluation->total = a + b;
  evaluation->terms = {a, b};
  if (gradient != nullptr) {
    gradient[0] = static_cast<float>(-2 * (1 - x) - 400 * x * (y - x * x));
    gradient[1] = static_cast<float>(200 * (y - x * x));
  }
  return true;
}

bool NonFiniteInjector::Evaluate(std::span<const int64_t> samples, const float* parameters,
                                 ObjectiveEvaluation* evaluation, float* gradient) {
  const int call = calls_++;
  if (!inner_->Evaluate(samples, parameters, evaluation, gradient)) return false;
  if (failing_calls.count(call)) return false;
  if (nan_loss_calls.count(call) || (nan_loss_from_call >= 0 && call >= nan_loss_from_call)) {
    evaluation->total = std::numeric_limits<double>::quiet_NaN();
  }
  if (inf_gradient_calls.count(call) && gradient != nullptr) {
    gradient[NumParameters() - 1] = std::numeric_limits<float>::infinity();
  }
  return true;
}

}  // namespace ssli::solver::test
