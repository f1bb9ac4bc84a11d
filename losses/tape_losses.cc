#include "losses/tape_losses.h"

#include <cstdint>
#include <vector>

#include <glog/logging.h>

#include "losses/best_mode.h"
#include "nets/ops_basic.h"
#include "nets/ops_loss.h"

namespace ssli::losses {
namespace {

using nets::Var;

template <typename T>
Var<T> ZeroLoss(const Var<T>& like) {
  return like.tape()->Zeros(1, 1);
}

// sum_i weights[i] * x[i] for an (n x 1) x.
template <typename T>
Var<T> WeightedSum(const Var<T>& x, const std::vector<double>& weights) {
  CHECK_EQ(static_cast<int64_t>(weights.size()), x.size());
  return nets::Sum(nets::Mul(x, x.tape()->Constant(x.rows(), 1, weights.data())));
}

}  // namespace

template <typename T>
Var<T> TrajectoryRegressionLoss(const Var<T>& reg, const FutureTruth& truth, int num_modes,
                                double beta) {
  const int steps = truth.num_steps();
  CHECK_EQ(reg.rows(), truth.num_actors());
  CHECK_EQ(reg.cols(), num_modes * steps * 2);
  const std::vector<BestMode> best = FindBestModes(truth, num_modes, reg.value());
  std::vector<int32_t> rows, cols;
  std::vector<T> targets;
  for (int i = 0; i < truth.num_actors(); ++i) {
    if (best[i].mode < 0) continue;
    for (int t = 0; t <= best[i].last_step; ++t) {
      if (!truth.valid(i, t)) continue;
      const int32_t col = 2 * (best[i].mode * steps + t);
      rows.insert(rows.end(), {i, i});
      cols.insert(cols.end(), {col, col + 1});
      targets.push_back(static_cast<T>(truth.x(i, t)));
      targets.push_back(static_cast<T>(truth.y(i, t)));
    }
  }
  if (rows.empty()) return ZeroLoss(reg);
  const Var<T> picked = nets::PickElements<T>(reg, rows, cols);
  const Var<T> target = reg.tape()->Constant(picked.rows(), 1, targets.data());
  // Normalised by the valid (actor, step) pairs, as the functor (LaneGCN num_reg).
  return nets::Scale(nets::Sum(nets::SmoothL1(picked, target, static_cast<T>(beta))),
                     static_cast<T>(1.0 / static_cast<double>(truth.num_valid_steps())));
}

template <typename T>
Var<T> ModeConfidenceLoss(const Var<T>& reg, const Var<T>& cls, const FutureTruth& truth,
                          int num_modes, double margin, double error_threshold, double ignore_gap,
                          int64_t* active_terms) {
  CHECK_EQ(reg.rows(), truth.num_actors());
  CHECK_EQ(reg.cols(), num_modes * truth.num_steps() * 2);
  CHECK_EQ(cls.rows(), truth.num_actors());
  CHECK_EQ(cls.cols(), num_modes);
  std::vector<int32_t> rows, best_cols, other_cols;
  std::vector<double> errors(num_modes);
  const T* scores = cls.value();
  for (int i = 0; i < truth.num_actors(); ++i) {
    const int last = truth.last_valid_step(i);
    if (last < 0) continue;
    EndpointErrors(truth, num_modes, reg.value(), i, last, errors.data());
    int best = 0;
    for (int k = 1; k < num_modes; ++k) {
      if (errors[k] < errors[best]) best = k;
    }
    if (!(errors[best] < error_threshold)) continue;
    const int64_t row = static_cast<int64_t>(i) * num_modes;
    for (int k = 0; k < num_modes; ++k) {
      if (!(errors[k] - errors[best] > ignore_gap)) continue;
      // The functor's active-term test, in T as the functor's Gradient().
      if (!(static_cast<double>(scores[row + best] - scores[row + k]) < margin)) continue;
      rows.push_back(i);
      best_cols.push_back(best);
      other_cols.push_back(k);
    }
  }
  if (active_terms != nullptr) *active_terms = static_cast<int64_t>(rows.size());
  if (rows.empty()) return ZeroLoss(cls);
  const Var<T> positive = nets::PickElements<T>(cls, rows, best_cols);
  const Var<T> negative = nets::PickElements<T>(cls, rows, other_cols);
  return nets::Scale(nets::Sum(nets::MaxMargin(positive, negative, static_cast<T>(margin))),
                     static_cast<T>(1.0 / static_cast<double>(rows.size())));
}

template <typename T>
Var<T> RangeGapLoss(const Var<T>& rg, const std::vector<RangeGapPair>& pairs, int num_modes,
                    double beta) {
  CHECK_EQ(rg.rows(), static_cast<int>(pairs.size()));
  CHECK_EQ(rg.cols(), num_modes);
  const std::vector<double> all_weights = PretextPairWeights(pairs);
  std::vector<int32_t> rows, cols;
  std::vector<T> labels;
  std::vector<double> weights;
  for (size_t p = 0; p < pairs.size(); ++p) {
    if (!IsScored(pairs[p])) continue;
    CHECK_LT(pairs[p].mode, num_modes) << "pair " << p;
    rows.push_back(static_cast<int32_t>(p));
    cols.push_back(pairs[p].mode);
    labels.push_back(static_cast<T>(pairs[p].label));
    weights.push_back(all_weights[p]);
  }
  if (rows.empty()) return ZeroLoss(rg);
  const Var<T> picked = nets::PickElements<T>(rg, rows, cols);
  const Var<T> label = rg.tape()->Constant(picked.rows(), 1, labels.data());
  return WeightedSum(nets::SmoothL1(picked, label, static_cast<T>(beta)), weights);
}

template <typename T>
Var<T> PretextClassLoss(const Var<T>& logits, const std::vector<ClassPair>& pairs, int num_modes,
                        int num_classes) {
  const int num_pairs = static_cast<int>(pairs.size());
  CHECK_EQ(logits.rows(), num_pairs);
  CHECK_EQ(logits.cols(), num_modes * num_classes);
  const std::vector<double> all_weights = PretextPairWeights(pairs);
  std::vector<int32_t> rows, cols;
  std::vector<double> weights;  // -w: the cost is -log softmax
  for (int p = 0; p < num_pairs; ++p) {
    if (!IsScored(pairs[p])) continue;
    CHECK_LT(pairs[p].mode, num_modes) << "pair " << p;
    CHECK(pairs[p].label >= 0 && pairs[p].label < num_classes)
        << "pair " << p << ": class " << pairs[p].label << " of " << num_classes;
    rows.push_back(p * num_modes + pairs[p].mode);
    cols.push_back(pairs[p].label);
    weights.push_back(-all_weights[p]);
  }
  if (rows.empty()) return ZeroLoss(logits);
  // One row per (pair, mode): the softmax runs over the classes of each mode.
  const Var<T> log_p = nets::LogSoftmax(logits.Reshape(num_pairs * num_modes, num_classes));
  return WeightedSum(nets::PickElements<T>(log_p, rows, cols), weights);
}

#define SSLI_INSTANTIATE_TAPE_LOSSES(T)                                                       \
  template Var<T> TrajectoryRegressionLoss(const Var<T>&, const FutureTruth&, int, double);   \
  template Var<T> ModeConfidenceLoss(const Var<T>&, const Var<T>&, const FutureTruth&, int,   \
                                     double, double, double, int64_t*);                       \
  template Var<T> RangeGapLoss(const Var<T>&, const std::vector<RangeGapPair>&, int, double); \
  template Var<T> PretextClassLoss(const Var<T>&, const std::vector<ClassPair>&, int, int);

SSLI_INSTANTIATE_TAPE_LOSSES(float)
SSLI_INSTANTIATE_TAPE_LOSSES(double)

}  // namespace ssli::losses
