#include "solver/training_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

namespace ssli::solver {
namespace {

constexpr int kMaxTableRows = 40;  // spread-out iterations shown by FullReport

std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Format(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  return buffer;
}

std::string Number(double v) { return Format("%.6g", v); }

// Accepted records' last loss, or NaN.
double LastAcceptedLoss(const std::vector<IterationRecord>& records) {
  for (auto it = records.rbegin(); it != records.rend(); ++it) {
    if (it->accepted) return it->loss;
  }
  return std::nan("");
}

double FirstAcceptedLoss(const std::vector<IterationRecord>& records) {
  for (const IterationRecord& r : records) {
    if (r.accepted) return r.loss;
  }
  return std::nan("");
}

// Indices of the records FullReport tabulates: up to kMaxTableRows spread
// evenly (always the first and the last), plus every rejected one.
std::vector<size_t> TableRows(const std::vector<IterationRecord>& records) {
  std::set<size_t> rows;
  const size_t n = records.size();
  if (n == 0) return {};
  if (n <= kMaxTableRows) {
    for (size_t i = 0; i < n; ++i) rows.insert(i);
  } else {
    for (int k = 0; k < kMaxTableRows; ++k) rows.insert(k * (n - 1) / (kMaxTableRows - 1));
  }
  for (size_t i = 0; i < n; ++i) {
    if (!records[i].accepted) rows.insert(i);
  }
  return {rows.begin(), rows.end()};
}

}  // namespace

const char* TerminationTypeName(TerminationType type) {
  switch (type) {
    case TerminationType::kNotRun:
      return "NOT_RUN";
    case TerminationType::kCompleted:
      return "COMPLETED";
    case TerminationType::kUserSuccess:
      return "USER_SUCCESS";
    case TerminationType::kUserFailure:
      return "USER_FAILURE";
    case TerminationType::kFailure:
      return "FAILURE";
  }
  return "UNKNOWN";
}

bool TrainingSummary::IsSolutionUsable() const {
  return termination_type == TerminationType::kCompleted ||
         termination_type == TerminationType::kUserSuccess;
}

std::string TrainingSummary::BriefReport() const {
  return Format(
      "ssli %s: %s, %lld iterations (%lld accepted, %lld rejected), loss %s -> %s, "
      "%.3f s. %s",
      solver.c_str(), TerminationTypeName(termination_type), static_cast<long long>(records.size()),
      static_cast<long long>(num_accepted), static_cast<long long>(num_rejected),
      Number(FirstAcceptedLoss(records)).c_str(), Number(LastAcceptedLoss(records)).c_str(),
      total_time_in_seconds, message.c_str());
}

std::string TrainingSummary::FullReport() const {
  std::string out;
  out += "ssli training report (" + solver + ")\n\n";
  out += "Termination: " + std::string(TerminationTypeName(termination_type)) + "\n";
  out += "Reason:      " + message + "\n\n";

  out += "Problem\n";
  out += Format("  %-26s %lld\n", "parameters", static_cast<long long>(num_parameters));
  std::string blocks;
  for (size_t b = 0; b < block_names.size(); ++b) {
    if (b > 0) blocks += ", ";
    blocks += block_names[b];
    if (b < block_sizes.size()) {
      blocks += ' ';
      blocks += std::to_string(block_sizes[b]);
    }
  }
  out += Format("  %-26s %zu (%s)\n", "parameter blocks", block_names.size(), blocks.c_str());
  out += Format("  %-26s %lld\n", "samples", static_cast<long long>(num_samples));
  out += Format("  %-26s %lld\n", "batches per epoch", static_cast<long long>(batches_per_epoch));
  if (records.empty()) {
    out += Format("  %-26s none (resumed after %lld)\n", "iterations",
                  static_cast<long long>(first_iteration));
  } else {
    out += Format("  %-26s %lld .. %lld (%zu this run, resumed after %lld)\n", "iterations",
                  static_cast<long long>(records.front().iteration),
                  static_cast<long long>(records.back().iteration), records.size(),
                  static_cast<long long>(first_iteration));
  }
  out += Format("  %-26s %lld / %lld\n", "accepted / rejected",
                static_cast<long long>(num_accepted), static_cast<long long>(num_rejected));

  out += "\nOptions\n";
  const nlohmann::ordered_json options =
      nlohmann::ordered_json::parse(options_json, nullptr, /*allow_exceptions=*/false);
  if (options.is_object()) {
    for (const auto& [key, value] : options.items()) {
      out += Format("  %-26s %s\n", key.c_str(), value.dump().c_str());
    }
  }

  // Per-epoch means of the accepted iterations.
  out += "\nLoss per epoch (mean over accepted iterations)\n";
  std::string header = Format("  %5s %6s %12s", "epoch", "iters", "loss");
  for (const std::string& name : term_names) header += Format(" %22s", name.c_str());
  out += header + "\n";
  std::map<int, std::pair<int64_t, std::vector<double>>> epochs;  // count, sums (loss, terms)
  for (const IterationRecord& r : records) {
    if (!r.accepted) continue;
    auto& [count, sums] = epochs[r.epoch];
    if (sums.empty()) sums.assign(1 + term_names.size(), 0.0);
    ++count;
    sums[0] += r.loss;
    for (size_t t = 0; t < term_names.size() && t < r.terms.size(); ++t) sums[1 + t] += r.terms[t];
  }
  for (const auto& [epoch, entry] : epochs) {
    const auto& [count, sums] = entry;
    std::string line =
        Format("  %5d %6lld %12.6g", epoch, static_cast<long long>(count), sums[0] / count);
    for (size_t t = 0; t < term_names.size(); ++t) line += Format(" %22.6g", sums[1 + t] / count);
    out += line + "\n";
  }

  const std::vector<size_t> rows = TableRows(records);
  out += Format("\nIterations (%zu of %zu shown; every rejected step is listed)\n", rows.size(),
                records.size());
  header = Format("  %8s %5s %3s %12s", "iter", "epoch", "ok", "loss");
  for (const std::string& name : term_names) header += Format(" %22s", name.c_str());
  header += Format(" %11s %9s %9s", "|gradient|", "lr", "time_ms");
  out += header + "\n";
  for (size_t i : rows) {
    const IterationRecord& r = records[i];
    std::string line = Format("  %8lld %5d %3s %12.6g", static_cast<long long>(r.iteration),
                              r.epoch, r.accepted ? "yes" : "NO", r.loss);
    for (size_t t = 0; t < term_names.size(); ++t) {
      line += Format(" %22.6g", t < r.terms.size() ? r.terms[t] : std::nan(""));
    }
    line +=
        Format(" %11.4e %9.2e %9.3f", r.gradient_norm, r.learning_rate, 1e3 * r.iteration_seconds);
    out += line + "\n";
  }

  // Gradient norms per block: the last accepted iteration and the mean.
  out += "\nGradient norm per block (last accepted iteration; mean over accepted iterations)\n";
  const IterationRecord* last_accepted = nullptr;
  std::vector<double> mean(block_names.size(), 0.0);
  for (const IterationRecord& r : records) {
    if (!r.accepted) continue;
    last_accepted = &r;
    for (size_t b = 0; b < mean.size() && b < r.block_gradient_norms.size(); ++b) {
      mean[b] += r.block_gradient_norms[b] / num_accepted;
    }
  }
  for (size_t b = 0; b < block_names.size(); ++b) {
    const double last_norm = last_accepted && b < last_accepted->block_gradient_norms.size()
                                 ? last_accepted->block_gradient_norms[b]
                                 : std::nan("");
    out += Format("  %-26s %12.4e %12.4e\n", block_names[b].c_str(), last_norm, mean[b]);
  }
  if (last_accepted && !last_accepted->extra_gradient_norms.empty()) {
    out += "\nExtra gradient norms (last accepted iteration)\n";
    for (const NamedValue& v : last_accepted->extra_gradient_norms) {
      out += Format("  %-26s %12.4e\n", v.name.c_str(), v.value);
    }
  }

  out += "\nTime (seconds)\n";
  const double phases = total_times.total();
  auto time_line = [&](const char* name, double seconds) {
    const double share = total_time_in_seconds > 0 ? 100.0 * seconds / total_time_in_seconds : 0;
    out += Format("  %-26s %12.4f  %5.1f%%\n", name, seconds, share);
  };
  time_line("data", total_times.data);
  time_line("forward", total_times.forward);
  time_line("backward", total_times.backward);
  time_line("update", total_times.update);
  time_line("other (solver, callbacks)", std::max(0.0, total_time_in_seconds - phases));
  time_line("total", total_time_in_seconds);
  int64_t samples = 0;
  for (const IterationRecord& r : records) samples += r.batch_size;
  if (total_time_in_seconds > 0) {
    out += Format("  %-26s %12.2f samples/s, %.2f iterations/s\n", "throughput",
                  samples / total_time_in_seconds, records.size() / total_time_in_seconds);
  }
  return out;
}

}  // namespace ssli::solver
