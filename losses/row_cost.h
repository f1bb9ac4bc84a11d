// The shape every loss term of docs/design.md §6 takes: a sum over rows
// (an actor's valid step, an active hinge term, a scored pair) of a
// templated per-row cost, Ceres-style, over a few inputs of one network
// output, plus the discrete decisions that choose the rows (best mode k*,
// active hinge terms, scored pairs), taken once per batch on the output
// values and shared by the value, the gradient and the tests.
//
// A term is a class with
//   static constexpr int kRowSize;           // inputs per row
//   struct Row { int64_t input[kRowSize]; ... };  // flat indices into the output
//   template <typename S> bool operator()(const Row&, const S* x, S* cost) const;
// where x[j] = output[row.input[j]] and false means the cost is not finite,
// and a Selection (RowSelection<Row>) made by the term's Select() or
// constructor. The row cost includes the row's share of the term's
// normaliser (1 / valid steps, 1 / active terms, the pair weight), so the
// term's value is the plain sum of its rows. row_cost_loss.h puts a term on
// the training tape (its gradient by ceres::Jet); SumRows() evaluates it in
// any scalar type (double, float or Jet: the functors' whole-batch
// operator() and the tests).
//
//   TrajectoryRegressionCost cost(truth, /*num_modes=*/6);
//   const auto selection = cost.Select(FindBestModes(truth, 6, reg));
//   double value;
//   SumRows(cost, selection, reg, &value);
#pragma once

#include <concepts>
#include <cstdint>
#include <vector>

#include "losses/scalar_part.h"

namespace ssli::losses {

// The rows a term scores on one batch and the count its rows are normalised
// by (valid (actor, step) pairs, active hinge terms, targets with a scored
// pair): a batch split in shards renormalises each shard's value by the
// shards' total count (solver/net_objective_sharded.cc).
template <typename Row>
struct RowSelection {
  std::vector<Row> rows;
  int64_t count = 0;
};

template <typename Term>
concept RowCostTerm = requires(const Term& term, const typename Term::Row& row, const double* x,
                               double* cost) {
  { Term::kRowSize } -> std::convertible_to<int>;
  { row.input[Term::kRowSize - 1] } -> std::convertible_to<int64_t>;
  { term(row, x, cost) } -> std::same_as<bool>;
};

// *cost = the sum of `term`'s row costs over selection.rows, the inputs read
// from `output`; 0 without rows. False iff a row's cost or the sum is not
// finite.
template <RowCostTerm Term, typename S>
bool SumRows(const Term& term, const RowSelection<typename Term::Row>& selection, const S* output,
             S* cost) {
  S sum(0.0);
  S x[Term::kRowSize];
  for (const typename Term::Row& row : selection.rows) {
    for (int j = 0; j < Term::kRowSize; ++j) x[j] = output[row.input[j]];
    S row_cost;
    if (!term(row, x, &row_cost)) return false;
    sum += row_cost;
  }
  *cost = sum;
  return IsFiniteScalar(*cost);
}

}  // namespace ssli::losses
