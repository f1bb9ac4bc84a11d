// The interface between the solvers and what they train: a loss over a
// flat float parameter vector, evaluated on a set of samples (scenes).
//
// The solvers own the sample order (shuffled per epoch from a seeded RNG,
// see adam_solver.h) and call Evaluate() with the sample indices of one
// batch; the objective collates those samples, runs the forward and
// backward passes, and returns the total loss, each named cost term, the
// gradient and how long each phase took. The network plugs in by
// implementing this class (solver/net_objective.h); the tests use small
// analytic objectives.
//
//   class MyObjective : public TrainingObjective {
//    public:
//     int64_t NumParameters() const override { return 4; }
//     int64_t NumSamples() const override { return data_.size(); }
//     std::vector<std::string> TermNames() const override { return {"squared_error"}; }
//     bool Evaluate(std::span<const int64_t> samples, const float* parameters,
//                   ObjectiveEvaluation* evaluation, float* gradient) override;
//   };
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace ssli::solver {

// A named slice [offset, offset + size) of the flat parameter vector; the
// solvers report a gradient norm per block (nets' ParameterLayout blocks).
struct ParameterBlockRange {
  std::string name;
  int64_t offset = 0;
  int64_t size = 0;
};

// Seconds spent per phase of one training iteration.
struct PhaseTimes {
  double data = 0;      // collating the batch (objective)
  double forward = 0;   // forward pass and losses (objective)
  double backward = 0;  // backward sweeps (objective)
  double update = 0;    // the optimiser step (solver)
  double total() const { return data + forward + backward + update; }
  PhaseTimes& operator+=(const PhaseTimes& o) {
    data += o.data, forward += o.forward, backward += o.backward, update += o.update;
    return *this;
  }
};

// A named diagnostic value, e.g. {"pretext_rg/a2a", 0.31}.
struct NamedValue {
  std::string name;
  double value = 0;
};

struct ObjectiveEvaluation {
  double total = 0;           // the loss being minimised
  std::vector<double> terms;  // one per TermNames(), in that order (as weighted in `total`)
  // Optional extra gradient norms the objective alone can compute, e.g. of
  // one term's gradient on one block (to show a stop-gradient at work).
  std::vector<NamedValue> extra_gradient_norms;
  PhaseTimes times;  // data, forward, backward; the solver fills `update`
};

class TrainingObjective {
 public:
  virtual ~TrainingObjective() = default;

  virtual int64_t NumParameters() const = 0;
  // Samples of one epoch; Evaluate() receives indices in [0, NumSamples()).
  virtual int64_t NumSamples() const = 0;
  // Names of the cost terms (ObjectiveEvaluation::terms), e.g.
  // {"trajectory_regression", "mode_confidence", "range_gap"}.
  virtual std::vector<std::string> TermNames() const = 0;
  // The parameter blocks gradient norms are reported for. Default: a single
  // block "parameters" covering everything.
  virtual std::vector<ParameterBlockRange> ParameterBlocks() const {
    return {{"parameters", 0, NumParameters()}};
  }

  // Evaluates the loss of the batch `samples` at `parameters`
  // (NumParameters() values). `gradient` is null (value only) or has
  // NumParameters() values to overwrite with d total / d parameters.
  // `evaluation` is overwritten. Returns false if the evaluation failed
  // (e.g. a non-finite loss detected by a cost functor); the solver then
  // rejects the step. Must be deterministic for equal arguments.
  virtual bool Evaluate(std::span<const int64_t> samples, const float* parameters,
                        ObjectiveEvaluation* evaluation, float* gradient) = 0;
};

}  // namespace ssli::solver
