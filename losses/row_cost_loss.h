// A loss term (row_cost.h) as one node of the nets/ tape, the way training
// evaluates every term of docs/design.md §6: the forward pass runs the
// term's per-row functor on each selected row with ceres::Jet<double,
// kRowSize> inputs seeded with the unit directions (as
// ceres::AutoDiffCostFunction does for one residual block), sums the rows'
// values into a 1 x 1 result and keeps each row's derivatives in the tape's
// arena; the backward sweep adds upstream adjoint x derivative into the
// adjoint of the output the rows read.
//
// Evaluated in double whatever the tape's scalar type: float values are
// widened, the sum is rounded to T once, so a float tape and the double
// functor differ only by the rounding of the inputs and of the result.
// Rows are the independent units of the sum (one actor step, one hinge
// term, one scored pair), so each Jet has only the few lanes of its row's
// inputs (2, 2, 1 or C) and the node costs O(inputs read), like the
// analytic gradient.
//
// Without rows (no valid future, no active hinge term, no scored pair) the
// result is a constant 0 that a backward sweep skips. A row whose cost is
// not finite makes the result NaN (the objective then rejects the step).
//
//   TrajectoryRegressionCost cost(truth, 6);
//   Var<float> reg_loss = RowCostLoss(cost, cost.Select(best), out.reg);
//   tape.Backward(reg_loss);
#pragma once

#include <cstdint>
#include <limits>

#include <ceres/jet.h>
#include <glog/logging.h>

#include "losses/row_cost.h"
#include "nets/tape.h"

namespace ssli::losses {
namespace internal {

// d cost / d output[index[i]] = slope[i] for the node's num rows x kRowSize inputs.
template <typename T>
struct RowCostStep final : nets::BackwardStep<T> {
  nets::TensorRecord<T>* input;
  const int64_t* index;
  const double* slope;
  int64_t count;
  RowCostStep(nets::TensorRecord<T>* input, const int64_t* index, const double* slope,
              int64_t count)
      : input(input), index(index), slope(slope), count(count) {}
  void Backward() override {
    T* d_input = input->tape->AdjointForAccumulate(input);
    if (d_input == nullptr) return;
    const double upstream = static_cast<double>(this->output->adjoint[0]);
    for (int64_t i = 0; i < count; ++i) {
      d_input[index[i]] += static_cast<T>(upstream * slope[i]);
    }
  }
};

}  // namespace internal

// The sum of `term`'s row costs over selection.rows on `output`'s tape (see
// the header comment). Every row input indexes `output`.
template <RowCostTerm Term, typename T>
nets::Var<T> RowCostLoss(const Term& term, const RowSelection<typename Term::Row>& selection,
                         const nets::Var<T>& output) {
  constexpr int kRowSize = Term::kRowSize;
  nets::Tape<T>* tape = output.tape();
  if (selection.rows.empty()) return tape->Zeros(1, 1);
  const int64_t num_rows = static_cast<int64_t>(selection.rows.size());
  for (const typename Term::Row& row : selection.rows) {
    for (int j = 0; j < kRowSize; ++j) {
      CHECK(row.input[j] >= 0 && row.input[j] < output.size())
          << Term::kName << ": row input " << row.input[j] << " outside an output of "
          << output.size() << " values";
    }
  }
  nets::Var<T> loss = tape->NewResult(1, 1, output.requires_grad());
  const T* values = output.value();
  double sum = 0;
  bool finite = true;
  if (loss.requires_grad()) {
    using Jet = ceres::Jet<double, kRowSize>;
    int64_t* index = tape->template NewArray<int64_t>(num_rows * kRowSize);
    double* slope = tape->template NewArray<double>(num_rows * kRowSize);
    Jet x[kRowSize];
    for (int64_t r = 0; r < num_rows; ++r) {
      const typename Term::Row& row = selection.rows[r];
      for (int j = 0; j < kRowSize; ++j) {
        x[j] = Jet(static_cast<double>(values[row.input[j]]), j);
        index[r * kRowSize + j] = row.input[j];
      }
      Jet cost;
      finite = term(row, x, &cost) && finite;
      sum += cost.a;
      for (int j = 0; j < kRowSize; ++j) slope[r * kRowSize + j] = cost.v[j];
    }
    tape->template Record<internal::RowCostStep<T>>(loss, output.record(), index, slope,
                                                    num_rows * kRowSize);
  } else {
    double x[kRowSize];
    for (const typename Term::Row& row : selection.rows) {
      for (int j = 0; j < kRowSize; ++j) x[j] = static_cast<double>(values[row.input[j]]);
      double cost;
      finite = term(row, x, &cost) && finite;
      sum += cost;
    }
  }
  loss.mutable_value()[0] = finite ? static_cast<T>(sum) : std::numeric_limits<T>::quiet_NaN();
  return loss;
}

}  // namespace ssli::losses
