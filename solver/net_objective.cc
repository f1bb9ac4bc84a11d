#include "solver/net_objective.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include <glog/logging.h>

#include "losses/best_mode.h"
#include "nets/ops_basic.h"
#include "solver/finite_var.h"
#include "solver/gradient_norms.h"
#include "solver/net_architecture.h"
#include "solver/seconds_since.h"
#include "solver/term_losses.h"

namespace ssli::solver {
namespace {

using Clock = std::chrono::steady_clock;
using losses::kNumMainLossTerms;
using nets::Var;

// Sum of `parts` (valid Vars), or an invalid Var when there is none.
Var<float> SumOf(const std::vector<Var<float>>& parts) {
  Var<float> total;
  for (const Var<float>& p : parts) total = total.valid() ? nets::Add(total, p) : p;
  return total;
}

}  // namespace

NetObjective::NetObjective(const nets::SsliNet* net, const io::DatasetCacheReader* cache,
                           const NetObjectiveOptions& options)
    : net_(net), cache_(cache), options_(options), params_(net->layout()) {
  CHECK(net_ != nullptr && cache_ != nullptr);
  std::string error;
  CHECK(options_.weights.IsValid(&error)) << error;
  const auto& names = losses::CostTermNames();
  for (int t = 0; t < kNumMainLossTerms; ++t) {
    term_names_.push_back(names[t]);
    term_tasks_.push_back(-1);
  }
  for (const interact::PretextTaskInfo& info : interact::kPretextTasks) {
    const int task = static_cast<int>(info.task);
    if (!options_.weights.enabled[task]) continue;
    CHECK(net_->config().pretext[task])
        << "pretext task " << info.short_name
        << " is enabled in the loss but the network has no head for it";
    term_names_.push_back(names[losses::PretextTermIndex(info.task)]);
    term_tasks_.push_back(task);
    any_pretext_ = true;
  }
  num_loss_terms_ = static_cast<int>(term_names_.size());
  if (net_->has_task_weights()) {
    for (int t = kNumMainLossTerms; t < num_loss_terms_; ++t) {
      term_names_.push_back(std::string("weight_") +
                            interact::kPretextTasks[term_tasks_[t]].short_name);
    }
  }
  blocks_ = NetParameterBlocks(*net_);
  CHECK(options_.shards >= 1 && options_.threads >= 1)
      << options_.shards << " shards, " << options_.threads << " threads";
  if (total_shards() > 1) {
    step_ = std::make_unique<nets::ShardedStep<float>>(*net_, options_.threads, options_.shards);
    for (int s = 0; s < options_.shards; ++s) {
      shard_batches_.push_back(std::make_unique<LabeledBatch>());
    }
  }
}

int NetObjective::total_shards() const {
  return options_.shards * (options_.ranks != nullptr ? options_.ranks->size() : 1);
}

bool NetObjective::Evaluate(std::span<const int64_t> samples, const float* parameters,
                            ObjectiveEvaluation* evaluation, float* gradient) {
  return EvaluateTerms(samples, parameters, std::vector<bool>(term_names_.size(), true), evaluation,
                       gradient);
}

bool NetObjective::EvaluateTerms(std::span<const int64_t> samples, const float* parameters,
                                 const std::vector<bool>& gradient_terms,
                                 ObjectiveEvaluation* evaluation, float* gradient) {
  CHECK_EQ(gradient_terms.size(), term_names_.size());
  *evaluation = ObjectiveEvaluation();
  data_error_.clear();
  if (total_shards() > 1) {
    return EvaluateSharded(samples, parameters, gradient_terms, evaluation, gradient);
  }

  // Data.
  Clock::time_point start = Clock::now();
  if (!batch_.Read(*cache_, samples, any_pretext_, &data_error_)) {
    evaluation->times.data = SecondsSince(start);
    LOG(ERROR) << data_error_;
    return false;
  }
  const losses::FutureTruth truth = batch_.Truth();
  evaluation->times.data = SecondsSince(start);

  // Forward and losses.
  start = Clock::now();
  std::copy(parameters, parameters + NumParameters(), params_.values());
  tape_.Reset();
  tape_.set_recording(gradient != nullptr);
  const nets::NetOutputs<float> out =
      net_->Forward(params_, batch_.batch(), batch_.pairs(), &tape_);
  bool finite = AllFinite(out.reg) && AllFinite(out.cls);
  for (int t = kNumMainLossTerms; t < static_cast<int>(term_tasks_.size()); ++t) {
    finite = finite && AllFinite(out.pretext[term_tasks_[t]]);
  }
  if (!finite) {
    evaluation->times.forward = SecondsSince(start);
    return false;
  }
  const int num_modes = net_->config().num_modes;
  // §6: one k* per actor, shared by the main terms and the pretext tasks
  // (the target's k* selects which of the K pretext outputs is scored).
  const std::vector<losses::BestMode> best =
      losses::FindBestModes(truth, num_modes, out.reg.value());
  Var<float> main_terms[kNumMainLossTerms];
  const std::array<TermLoss, kNumMainLossTerms> main_loss = MainLoss(out, truth, best, num_modes);
  for (int t = 0; t < kNumMainLossTerms; ++t) main_terms[t] = main_loss[t].loss;
  std::vector<nets::PretextTerm<float>> pretext_terms;
  for (int t = kNumMainLossTerms; t < num_loss_terms_; ++t) {
    nets::PretextTerm<float> term;
    term.task = term_tasks_[t];
    term.lambda = options_.weights.lambda[term.task];
    const TermLoss loss = PretextLoss(term.task, out.pretext[term.task], batch_.pairs(),
                                      batch_.pair_labels(), best, num_modes);
    term.loss = loss.loss;
    term.scored = loss.count > 0;
    pretext_terms.push_back(term);
  }
  for (const Var<float>& term : main_terms) evaluation->terms.push_back(term.value()[0]);
  for (const nets::PretextTerm<float>& term : pretext_terms) {
    evaluation->terms.push_back(net_->WeightedPretextTerm(params_, term));
  }
  if (net_->has_task_weights()) {
    evaluation->total =
        evaluation->terms[0] + evaluation->terms[1] +
        net_->PretextTotal(params_, std::span<const nets::PretextTerm<float>>(pretext_terms));
    for (const nets::PretextTerm<float>& term : pretext_terms) {
      evaluation->terms.push_back(net_->TaskWeight(params_, term.task));
    }
  } else {
    std::array<double, interact::kNumPretextTasks> pretext_values = {};
    for (const nets::PretextTerm<float>& term : pretext_terms) {
      pretext_values[term.task] = term.loss.value()[0];
    }
    evaluation->total = losses::TotalLoss(options_.weights, evaluation->terms[0],
                                          evaluation->terms[1], pretext_values);
  }
  evaluation->times.forward = SecondsSince(start);
  if (!std::isfinite(evaluation->total)) return false;
  if (gradient == nullptr) return true;

  // Backward: the pretext sweep under the stop-gradient mask, then the main one.
  start = Clock::now();
  params_.ZeroGradients();
  std::vector<nets::PretextTerm<float>> swept_pretext;
  for (int t = kNumMainLossTerms; t < num_loss_terms_; ++t) {
    if (gradient_terms[t]) swept_pretext.push_back(pretext_terms[t - kNumMainLossTerms]);
  }
  if (!swept_pretext.empty()) {
    net_->BackwardPretext(&params_, std::span<const nets::PretextTerm<float>>(swept_pretext),
                          &tape_);
  }
  if (any_pretext_ && options_.pretext_block_norms) {
    for (const ParameterBlockRange& b : blocks_) {
      evaluation->extra_gradient_norms.push_back(
          {"pretext/" + b.name, GradientNorm(params_.gradients(), b.offset, b.size)});
    }
  }
  std::vector<Var<float>> main_parts;
  for (int t = 0; t < kNumMainLossTerms; ++t) {
    if (gradient_terms[t] && main_terms[t].requires_grad()) main_parts.push_back(main_terms[t]);
  }
  if (const Var<float> main = SumOf(main_parts); main.valid()) tape_.Backward(main);
  std::copy(params_.gradients(), params_.gradients() + NumParameters(), gradient);
  evaluation->times.backward = SecondsSince(start);
  // A NaN can hide from the forward values (a ReLU may map it to 0) and
  // still reach the gradient.
  return std::all_of(gradient, gradient + NumParameters(),
                     [](float g) { return std::isfinite(g); });
}

}  // namespace ssli::solver
