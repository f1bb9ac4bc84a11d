#include "tests/nets/gradient_check.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "nets/ops_basic.h"

namespace ssli::nets::test {
namespace {

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// R: magnitudes in [0.5, 1.5] / sqrt(n) with random signs, so that L stays
// O(1) whatever the output size and its rounding error stays ~1e-16.
std::vector<double> OutputWeights(int64_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double scale = 1.0 / std::sqrt(static_cast<double>(std::max<int64_t>(n, 1)));
  std::vector<double> r(n);
  for (double& v : r) v = scale * Uniform(rng, 0.5, 1.5) * (rng() & 1 ? 1.0 : -1.0);
  return r;
}

// L = sum(R .* f(inputs)) with the inputs as parameter leaves (gradients into `grads`).
double Evaluate(const TapeFunction& f, std::vector<TestMatrix>& inputs,
                std::vector<std::vector<double>>* grads, const std::vector<double>* weights_in,
                std::vector<double>* weights_out, uint64_t seed) {
  Tape<double> tape;
  tape.set_recording(grads != nullptr);
  std::vector<Var<double>> vars;
  for (size_t i = 0; i < inputs.size(); ++i) {
    double* g = grads ? (*grads)[i].data() : nullptr;
    vars.push_back(tape.Parameter(inputs[i].values.data(), g, inputs[i].rows, inputs[i].cols));
  }
  Var<double> y = f(&tape, vars);
  std::vector<double> r;
  if (weights_in) {
    r = *weights_in;
  } else {
    r = OutputWeights(y.size(), seed);
  }
  CHECK_EQ(static_cast<int64_t>(r.size()), y.size());
  if (weights_out) *weights_out = r;
  Var<double> loss = Sum(Mul(y, tape.Constant(y.rows(), y.cols(), r.data())));
  if (grads && loss.requires_grad()) tape.Backward(loss);
  return loss.value()[0];
}

}  // namespace

TestMatrix RandomMatrix(int rows, int cols, uint64_t seed, double lo, double hi) {
  std::mt19937_64 rng(seed);
  TestMatrix m;
  m.rows = rows;
  m.cols = cols;
  m.values.resize(static_cast<size_t>(rows) * cols);
  for (double& v : m.values) v = Uniform(rng, lo, hi);
  return m;
}

double MaxRelativeError(std::span<const double> a, std::span<const double> b, double floor) {
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double scale = std::max({std::abs(a[i]), std::abs(b[i]), floor});
    worst = std::max(worst, std::abs(a[i] - b[i]) / scale);
  }
  return worst;
}

::testing::AssertionResult CheckTapeGradients(const TapeFunction& f, std::vector<TestMatrix> inputs,
                                              const GradientCheckOptions& options) {
  std::vector<std::vector<double>> grads;
  for (const TestMatrix& m : inputs) grads.emplace_back(m.values.size(), 0.0);
  std::vector<double> weights;
  Evaluate(f, inputs, &grads, nullptr, &weights, options.seed);
  const double h = options.step;
  double worst = 0;
  std::string where = "no element checked";
  for (size_t i = 0; i < inputs.size(); ++i) {
    if (!options.check_input.empty() && !options.check_input[i]) continue;
    for (size_t e = 0; e < inputs[i].values.size(); ++e) {
      const double x0 = inputs[i].values[e];
      double l[4];
      const double offsets[4] = {2 * h, h, -h, -2 * h};
      for (int k = 0; k < 4; ++k) {
        inputs[i].values[e] = x0 + offsets[k];
        l[k] = Evaluate(f, inputs, nullptr, &weights, nullptr, options.seed);
      }
      inputs[i].values[e] = x0;
      const double fd = (-l[0] + 8 * l[1] - 8 * l[2] + l[3]) / (12 * h);
      const double g = grads[i][e];
      const double err = std::abs(fd - g) / std::max({std::abs(fd), std::abs(g), options.floor});
      if (err > worst || where == "no element checked") {
        if (err >= worst) {
          worst = err;
          std::ostringstream s;
          s << "input " << i << " element " << e << ": finite difference " << fd << ", tape " << g;
          where = s.str();
        }
      }
    }
  }
  if (worst < options.tolerance) return ::testing::AssertionSuccess() << "max error " << worst;
  return ::testing::AssertionFailure() << "max relative error " << worst << " at " << where;
}

}  // namespace ssli::nets::test

namespace ssli::nets::test {

void RandomizeParameters(uint64_t seed, Parameters<double>* params) {
  params->Initialize(seed);
  std::mt19937_64 rng(seed + 1000);
  for (int64_t i = 0; i < params->size(); ++i) params->values()[i] += Uniform(rng, -0.3, 0.3);
}

::testing::AssertionResult CheckLayerGradients(const ParameterLayout& layout,
                                               const LayerFunction& f,
                                               std::vector<TestMatrix> inputs,
                                               const LayerCheckOptions& options) {
  Parameters<double> params(layout);
  RandomizeParameters(options.parameter_seed, &params);
  // Inputs first, through the generic checker (parameters fixed).
  ::testing::AssertionResult input_result = CheckTapeGradients(
      [&](Tape<double>* tape, std::span<const Var<double>> in) { return f(params, tape, in); },
      inputs, options.gradient);
  if (!input_result) return input_result;

  // Then the parameters: analytic gradient by one sweep, differences by re-evaluation.
  std::vector<double> weights;
  auto evaluate = [&](bool with_gradient) {
    Tape<double> tape;
    tape.set_recording(with_gradient);
    std::vector<Var<double>> vars;
    for (TestMatrix& m : inputs) vars.push_back(tape.Constant(m.rows, m.cols, m.values.data()));
    Var<double> y = f(params, &tape, vars);
    if (weights.empty()) weights = OutputWeights(y.size(), options.gradient.seed);
    Var<double> loss = Sum(Mul(y, tape.Constant(y.rows(), y.cols(), weights.data())));
    if (with_gradient) tape.Backward(loss);
    return loss.value()[0];
  };
  params.ZeroGradients();
  evaluate(true);
  const std::vector<double> analytic(params.gradients(), params.gradients() + params.size());
  const int64_t n = params.size();
  const int64_t stride = std::max<int64_t>(1, n / options.max_parameters);
  const double h = options.gradient.step;
  double worst = 0;
  std::string where = "no parameter checked";
  for (int64_t i = 0; i < n; i += stride) {
    double* v = params.values() + i;
    const double x0 = *v;
    double l[4];
    const double offsets[4] = {2 * h, h, -h, -2 * h};
    for (int k = 0; k < 4; ++k) {
      *v = x0 + offsets[k];
      l[k] = evaluate(false);
    }
    *v = x0;
    const double fd = (-l[0] + 8 * l[1] - 8 * l[2] + l[3]) / (12 * h);
    const double err = std::abs(fd - analytic[i]) /
                       std::max({std::abs(fd), std::abs(analytic[i]), options.gradient.floor});
    if (err >= worst) {
      worst = err;
      std::ostringstream s;
      int p = 0;
      while (p + 1 < static_cast<int>(layout.parameters().size()) &&
             layout.parameters()[p + 1].offset <= i) {
        ++p;
      }
      s << layout.parameters()[p].name << " [" << i - layout.parameters()[p].offset
        << "]: finite difference " << fd << ", tape " << analytic[i];
      where = s.str();
    }
  }
  if (worst < options.gradient.tolerance) {
    return ::testing::AssertionSuccess()
           << input_result.message() << "; parameters max error " << worst;
  }
  return ::testing::AssertionFailure()
         << "parameter max relative error " << worst << " at " << where;
}

}  // namespace ssli::nets::test
