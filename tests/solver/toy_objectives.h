// Small analytic TrainingObjectives for the solver tests.
//
// LinearRegressionObjective: y_i = w* . x_i + b* exactly (noise-free), loss
// = mean over the batch of 0.5 (w . x_i + b - y_i)^2, so every batch is
// minimised at the known optimum (w*, b*). Deterministic, records the
// batches it saw and reports fixed phase times (data 1 ms, forward 2 ms,
// backward 3 ms per call) so report arithmetic is checkable.
//
// RosenbrockObjective: f(x, y) = (1 - x)^2 + 100 (y - x^2)^2, minimum 0 at
// (1, 1), one sample, two terms and two blocks.
//
// NonFiniteInjector: wraps an objective and, on chosen (0-based) calls,
// makes the loss NaN, a gradient entry Inf, or Evaluate return false.
#pragma once

#include <array>
#include <cstdint>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "solver/training_objective.h"

namespace ssli::solver::test {

class LinearRegressionObjective : public TrainingObjective {
 public:
  static constexpr std::array<double, 3> kWeights = {1.5, -2.0, 0.5};
  static constexpr double kBias = 0.25;

  LinearRegressionObjective(int num_samples, uint64_t seed);

  int64_t NumParameters() const override { return 4; }
  int64_t NumSamples() const override { return static_cast<int64_t>(x_.size()); }
  std::vector<std::string> TermNames() const override { return {"squared_error"}; }
  std::vector<ParameterBlockRange> ParameterBlocks() const override {
    return {{"weights", 0, 3}, {"bias", 3, 1}};
  }
  bool Evaluate(std::span<const int64_t> samples, const float* parameters,
                ObjectiveEvaluation* evaluation, float* gradient) override;

  int calls() const { return calls_; }
  const std::vector<std::vector<int64_t>>& batches() const { return batches_; }

 private:
  std::vector<std::array<double, 3>> x_;
  std::vector<double> y_;
  int calls_ = 0;
  std::vector<std::vector<int64_t>> batches_;
};

class RosenbrockObjective : public TrainingObjective {
 public:
  int64_t NumParameters() const override { return 2; }
  int64_t NumSamples() const override { return 1; }
  std::vector<std::string> TermNames() const override { return {"a_term", "b_term"}; }
  std::vector<ParameterBlockRange> ParameterBlocks() const override {
    return {{"x", 0, 1}, {"y", 1, 1}};
  }
  bool Evaluate(std::span<const int64_t> samples, const float* parameters,
                ObjectiveEvaluation* evaluation, float* gradient) override;
};

class NonFiniteInjector : public TrainingObjective {
 public:
  explicit NonFiniteInjector(TrainingObjective* inner) : inner_(inner) {}
  std::set<int> nan_loss_calls, inf_gradient_calls, failing_calls;
  // Every call from this one on (0-based) gets a NaN loss; -1: never.
  int nan_loss_from_call = -1;

  int64_t NumParameters() const override { return inner_->NumParameters(); }
  int64_t NumSamples() const override { return inner_->NumSamples(); }
  std::vector<std::string> TermNames() const override { return inner_->TermNames(); }
  std::vector<ParameterBlockRange> ParameterBlocks() const override {
    return inner_->ParameterBlocks();
  }
  bool Evaluate(std::span<const int64_t> samples, const float* parameters,
                ObjectiveEvaluation* evaluation, float* gradient) override;
  int calls() const { return calls_; }

 private:
  TrainingObjective* inner_;
  int calls_ = 0;
};

}  // namespace ssli::solver::test
