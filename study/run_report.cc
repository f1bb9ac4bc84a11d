#include "study/run_report.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/output_files.h"
#include "study/svg_plot.h"

namespace ssli::study {
namespace {

using Json = nlohmann::ordered_json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Format(const char* format, ...) {
  char buffer[1024];
  va_list args;
  va_start(args, format);
  vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  return buffer;
}

// Names in first-seen order with a value per step (NaN where absent).
class NamedColumns {
 public:
  void Set(const std::string& name, size_t step, double value) {
    auto it = index_.find(name);
    if (it == index_.end()) {
      it = index_.emplace(name, names_.size()).first;
      names_.push_back(name);
      values_.emplace_back();
    }
    std::vector<double>& column = values_[it->second];
    if (column.size() <= step) column.resize(step + 1, kNaN);
    column[step] = value;
  }
  const std::vector<std::string>& names() const { return names_; }
  double Get(size_t column, size_t step) const {
    return step < values_[column].size() ? values_[column][step] : kNaN;
  }

 private:
  std::map<std::string, size_t> index_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> values_;
};

struct Step {
  int64_t step = 0;
  int epoch = 0;
  int batch_size = 0;
  bool accepted = false;
  double loss = kNaN;
  double learning_rate = kNaN;
  double data = 0, forward = 0, backward = 0, update = 0, iteration = 0;
  bool has_val = false;
  double val_fde6 = kNaN, val_mr6 = kNaN, val_ade6 = kNaN, val_fde1 = kNaN;
  bool lbfgs = false;
};

struct RunLog {
  std::vector<Step> steps;
  NamedColumns terms, blocks, pretext;
};

double Num(const Json& j, const char* key) {
  if (!j.contains(key) || !j.at(key).is_number()) return kNaN;
  return j.at(key).get<double>();
}

bool ReadRunLog(const std::string& path, RunLog* log, std::string* error) {
  std::string text;
  if (!io::ReadFileToString(path, &text, error)) return false;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (line.empty()) continue;
    const Json j = Json::parse(line, nullptr, /*allow_exceptions=*/false);
    const bool last = lines.peek() == std::char_traits<char>::eof();
    if (!j.is_object() || !j.contains("step") || !j["step"].is_number_integer()) {
      if (last) break;  // torn by a crash mid-write
      *error = path + ":" + std::to_string(number) + ": not a train_log record";
      return false;
    }
    Step s;
    s.step = j["step"].get<int64_t>();
    s.epoch = j.value("epoch", 0);
    s.batch_size = j.value("batch_size", 0);
    s.accepted = j.value("accepted", false);
    s.loss = Num(j, "loss");
    s.learning_rate = Num(j, "learning_rate");
    s.lbfgs = j.value("solver", "") == "lbfgs";
    if (j.contains("time") && j["time"].is_object()) {
      const Json& t = j["time"];
      s.data = Num(t, "data"), s.forward = Num(t, "forward"), s.backward = Num(t, "backward");
      s.update = Num(t, "update"), s.iteration = Num(t, "iteration");
    }
    if (j.contains("val") && j["val"].is_object()) {
      const Json& v = j["val"];
      s.has_val = true;
      s.val_fde6 = Num(v, "min_fde_6"), s.val_mr6 = Num(v, "miss_rate_6");
      s.val_ade6 = Num(v, "min_ade_6"), s.val_fde1 = Num(v, "min_fde_1");
    }
    const size_t index = log->steps.size();
    auto columns = [&](const char* key, NamedColumns* out, const std::string& strip) {
      if (!j.contains(key) || !j[key].is_object()) return;
      for (const auto& [name, value] : j[key].items()) {
        std::string n = name;
        if (!strip.empty()) {
          if (n.rfind(strip, 0) != 0) continue;
          n = n.substr(strip.size());
        }
        out->Set(n, index, value.is_number() ? value.get<double>() : kNaN);
      }
    };
    columns("terms", &log->terms, "");
    columns("grad_norm_blocks", &log->blocks, "");
    columns("extra_grad_norms", &log->pretext, "pretext/");
    log->steps.push_back(s);
  }
  return true;
}

bool IsPretextReachable(const std::string& block) {
  return block == "a2a" || block.rfind("pretext_", 0) == 0;
}

std::string OptionsSection(const Json& options) {
  std::string out = "Options\n";
  for (const auto& [key, value] : options.items()) {
    out += Format("  %-28s %s\n", key.c_str(), value.dump().c_str());
  }
  return out;
}

std::string TerminationSection(const std::string& run_dir, const RunLog& log) {
  std::string out = "Termination\n";
  std::string text, error;
  const std::string path = run_dir + "/run_summary.json";
  const Json summary = io::ReadFileToString(path, &text, &error)
                           ? Json::parse(text, nullptr, /*allow_exceptions=*/false)
                           : Json();
  if (summary.is_object()) {
    out += Format("  %-28s %s\n", "type", summary.value("termination", "?").c_str());
    out += Format("  %-28s %s\n", "reason", summary.value("message", "?").c_str());
    out += Format("  %-28s %s\n", "training set", summary.value("train", "").c_str());
    if (summary.contains("val")) {
      out += Format("  %-28s %s\n", "validation set", summary.value("val", "").c_str());
    }
    if (summary.contains("num_parameters")) {
      out += Format("  %-28s %lld\n", "parameters",
                    static_cast<long long>(summary["num_parameters"].get<int64_t>()));
    }
    if (summary.contains("last_validation") && summary["last_validation"].value("targets", 0) > 0) {
      const Json& v = summary["last_validation"];
      out += Format(
          "  %-28s minFDE_6 %.4g m  MR_6 %.4g %%  minADE_6 %.4g m  minFDE_1 %.4g m (%d targets)\n",
          "final validation", Num(v, "min_fde_6"), 100.0 * Num(v, "miss_rate_6"),
          Num(v, "min_ade_6"), Num(v, "min_fde_1"), v.value("targets", 0));
      out += Format("  %-28s %.4g m\n", "best minFDE_6", Num(summary, "best_score"));
    }
    if (summary.contains("lbfgs")) {
      out += Format("  %-28s %s\n", "ceres", summary.value("lbfgs", "").c_str());
    }
  } else {
    out += "  no run_summary.json: the run is still going or was interrupted\n";
  }
  int64_t accepted = 0, rejected = 0;
  for (const Step& s : log.steps) (s.accepted ? accepted : rejected) += 1;
  if (!log.steps.empty()) {
    out += Format("  %-28s %lld .. %lld (%lld accepted, %lld rejected)\n", "logged steps",
                  static_cast<long long>(log.steps.front().step),
                  static_cast<long long>(log.steps.back().step), static_cast<long long>(accepted),
                  static_cast<long long>(rejected));
  }
  return out;
}

std::string CurvesSection(const RunLog& log) {
  const auto& names = log.terms.names();
  std::string out = "Cost per epoch (mean over accepted logged steps; val at the epoch end)\n";
  std::string header = Format("  %5s %6s %11s", "epoch", "steps", "loss");
  for (const std::string& n : names) header += Format(" %21s", n.c_str());
  header += Format(" %10s %7s", "minFDE_6", "MR_6%");
  out += header + "\n";
  std::map<int, std::vector<size_t>> epochs;
  for (size_t i = 0; i < log.steps.size(); ++i) epochs[log.steps[i].epoch].push_back(i);
  for (const auto& [epoch, indices] : epochs) {
    double loss = 0;
    std::vector<double> terms(names.size(), 0.0);
    int count = 0;
    const Step* val = nullptr;
    for (size_t i : indices) {
      const Step& s = log.steps[i];
      if (s.has_val) val = &s;
      if (!s.accepted) continue;
      ++count;
      loss += s.loss;
      for (size_t t = 0; t < names.size(); ++t) terms[t] += log.terms.Get(t, i);
    }
    std::string line = Format("  %5d %6d %11.5g", epoch, count, count ? loss / count : kNaN);
    for (size_t t = 0; t < names.size(); ++t)
      line += Format(" %21.5g", count ? terms[t] / count : kNaN);
    line += val ? Format(" %10.4f %7.2f", val->val_fde6, 100.0 * val->val_mr6)
                : Format(" %10s %7s", "-", "-");
    out += line + "\n";
  }
  // First / last / best of every curve.
  out += "\nCost curves (accepted steps): first -> last (min at step)\n";
  auto curve = [&](const std::string& name, auto value_of) {
    double first = kNaN, last = kNaN, best = kNaN;
    int64_t best_step = 0;
    for (size_t i = 0; i < log.steps.size(); ++i) {
      if (!log.steps[i].accepted) continue;
      const double v = value_of(i);
      if (!std::isfinite(v)) continue;
      if (!std::isfinite(first)) first = v;
      last = v;
      if (!(v >= best)) best = v, best_step = log.steps[i].step;
    }
    out += Format("  %-28s %12.5g -> %12.5g  (%.5g at step %lld)\n", name.c_str(), first, last,
                  best, static_cast<long long>(best_step));
  };
  curve("loss", [&](size_t i) { return log.steps[i].loss; });
  for (size_t t = 0; t < names.size(); ++t) {
    curve(names[t], [&](size_t i) { return log.terms.Get(t, i); });
  }
  return out;
}

std::string GradientSection(const RunLog& log, double* max_outside) {
  std::string out = "Gradient norm per block (accepted steps: mean, last, max)";
  const auto& pretext = log.pretext.names();
  out += pretext.empty() ? "\n" : "; pretext-only sweep (mean, max)\n";
  out += Format("  %-16s %12s %12s %12s", "block", "mean", "last", "max");
  if (!pretext.empty()) out += Format(" %14s %14s", "pretext mean", "pretext max");
  out += "\n";
  *max_outside = pretext.empty() ? -1 : 0;
  for (size_t b = 0; b < log.blocks.names().size(); ++b) {
    const std::string& name = log.blocks.names()[b];
    double sum = 0, last = kNaN, max = 0;
    int count = 0;
    for (size_t i = 0; i < log.steps.size(); ++i) {
      const double v = log.blocks.Get(b, i);
      if (!log.steps[i].accepted || !std::isfinite(v)) continue;
      sum += v, last = v, max = std::max(max, v), ++count;
    }
    std::string line =
        Format("  %-16s %12.4e %12.4e %12.4e", name.c_str(), count ? sum / count : kNaN, last, max);
    const auto it = std::find(pretext.begin(), pretext.end(), name);
    if (it != pretext.end()) {
      const size_t p = it - pretext.begin();
      double psum = 0, pmax = 0;
      int pcount = 0;
      for (size_t i = 0; i < log.steps.size(); ++i) {
        const double v = log.pretext.Get(p, i);
        if (!std::isfinite(v)) continue;
        psum += v, pmax = std::max(pmax, v), ++pcount;
      }
      line += Format(" %14.4e %14.4e", pcount ? psum / pcount : kNaN, pmax);
      if (!IsPretextReachable(name)) *max_outside = std::max(*max_outside, pmax);
    }
    out += line + "\n";
  }
  if (!pretext.empty()) {
    out += *max_outside == 0
               ? "  pretext gradients are confined to A2A and the pretext heads (exactly 0 on "
                 "every other block, SPEC §6)\n"
               : Format(
                     "  WARNING: pretext gradient reached a block outside A2A and the pretext "
                     "heads (max norm %.4e)\n",
                     *max_outside);
  }
  return out;
}

std::string TimeSection(const std::string& run_dir, const RunLog& log, double* scenes_per_second) {
  double data = 0, forward = 0, backward = 0, update = 0, iteration = 0, scenes = 0;
  for (const Step& s : log.steps) {
    data += s.data, forward += s.forward, backward += s.backward, update += s.update;
    iteration += s.iteration, scenes += s.batch_size;
  }
  const double phases = data + forward + backward + update;
  auto pct = [&](double v) { return phases > 0 ? 100.0 * v / phases : 0.0; };
  std::string out = "Time (logged steps)\n";
  out += Format("  %-28s %10.3f s  %5.1f %%\n", "data", data, pct(data));
  out += Format("  %-28s %10.3f s  %5.1f %%\n", "forward", forward, pct(forward));
  out += Format("  %-28s %10.3f s  %5.1f %%\n", "backward", backward, pct(backward));
  out += Format("  %-28s %10.3f s  %5.1f %%\n", "update", update, pct(update));
  out += Format("  %-28s %10.3f s  (other: %.3f s)\n", "steps total", iteration,
                std::max(0.0, iteration - phases));
  std::string text, error;
  if (io::ReadFileToString(run_dir + "/run_summary.json", &text, &error)) {
    const Json summary = Json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (summary.is_object() && summary.contains("time")) {
      for (const char* part : {"validation", "checkpoints", "logging"}) {
        out += Format("  %-28s %10.3f s  (last session)\n", part, Num(summary["time"], part));
      }
      out += Format("  %-28s %10.3f s  (last session, with validation and checkpoints)\n",
                    "solver wall", Num(summary["time"], "total"));
    }
  }
  *scenes_per_second = iteration > 0 ? scenes / iteration : 0.0;
  out += "\nThroughput\n";
  out += Format("  %-28s %10.2f scenes/s  (%.3f s per step, %.1f scenes per step)\n", "training",
                *scenes_per_second, log.steps.empty() ? 0.0 : iteration / log.steps.size(),
                log.steps.empty() ? 0.0 : scenes / log.steps.size());
  return out;
}

LinePlot MakePlot(const char* title, const char* x_label, const char* y_label, bool log_y) {
  LinePlot plot;
  plot.title = title;
  plot.x_label = x_label;
  plot.y_label = y_label;
  plot.log_y = log_y;
  return plot;
}

bool WritePlots(const std::string& run_dir, const RunLog& log, std::vector<std::string>* written,
                std::string* error) {
  std::vector<double> steps;
  for (const Step& s : log.steps) steps.push_back(static_cast<double>(s.step));
  auto column = [&](const NamedColumns& c, size_t k) {
    std::vector<double> y;
    for (size_t i = 0; i < log.steps.size(); ++i) {
      y.push_back(log.steps[i].accepted ? c.Get(k, i) : kNaN);
    }
    return y;
  };
  std::vector<std::pair<std::string, LinePlot>> plots;
  LinePlot loss = MakePlot("training cost per step", "step", "cost", true);
  std::vector<double> total;
  for (const Step& s : log.steps) total.push_back(s.accepted ? s.loss : kNaN);
  loss.series.push_back({"total", steps, total});
  for (size_t t = 0; t < log.terms.names().size(); ++t) {
    loss.series.push_back({log.terms.names()[t], steps, column(log.terms, t)});
  }
  plots.emplace_back("loss_curves.svg", loss);
  LinePlot grads = MakePlot("gradient norm per block", "step", "norm", true);
  for (size_t b = 0; b < log.blocks.names().size(); ++b) {
    grads.series.push_back({log.blocks.names()[b], steps, column(log.blocks, b)});
  }
  plots.emplace_back("gradient_norms.svg", grads);
  if (!log.pretext.names().empty()) {
    LinePlot pretext =
        MakePlot("pretext-only gradient norm per block (0 is not drawn)", "step", "norm", true);
    for (size_t b = 0; b < log.pretext.names().size(); ++b) {
      pretext.series.push_back({log.pretext.names()[b], steps, column(log.pretext, b)});
    }
    plots.emplace_back("pretext_gradient_norms.svg", pretext);
  }
  // Distances on the left axis (metres), the miss rate on its own (a
  // fraction), so that neither flattens the other.
  LinePlot val = MakePlot("validation (targets)", "epoch", "metres", false);
  val.y2_label = "MR_6 (fraction)";
  val.y2_min = 0, val.y2_max = 1;
  PlotSeries fde6{"minFDE_6 (m)", {}, {}}, mr6{"MR_6", {}, {}, /*right_axis=*/true},
      ade6{"minADE_6 (m)", {}, {}}, fde1{"minFDE_1 (m)", {}, {}};
  for (const Step& s : log.steps) {
    if (!s.has_val) continue;
    auto add = [&s](PlotSeries* series, double value) {
      series->x.push_back(s.epoch + 1.0);  // after epoch e + 1 epochs of training
      series->y.push_back(value);
    };
    add(&fde6, s.val_fde6);
    add(&mr6, s.val_mr6);
    add(&ade6, s.val_ade6);
    add(&fde1, s.val_fde1);
  }
  if (!fde6.x.empty()) {
    val.series = {fde6, mr6, ade6, fde1};
    plots.emplace_back("validation.svg", val);
  }
  for (const auto& [name, plot] : plots) {
    const std::string path = run_dir + "/" + name;
    io::RemoveStaleTemporaryFiles(path);  // of a killed earlier report
    if (!io::WriteFileAtomically(path, plot.ToSvg(), error)) return false;
    written->push_back(path);
  }
  return true;
}

}  // namespace

bool MakeRunReport(const std::string& run_dir, bool write_plots, RunReport* report,
                   std::string* error) {
  *report = RunReport();
  std::string text;
  const std::string options_path = run_dir + "/options.json";
  if (!io::ReadFileToString(options_path, &text, error)) return false;
  const Json options = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!options.is_object()) {
    *error = options_path + ": not a JSON object";
    return false;
  }
  RunLog log;
  if (!ReadRunLog(run_dir + "/train_log.jsonl", &log, error)) return false;
  report->steps = static_cast<int64_t>(log.steps.size());

  std::string& out = report->text;
  out += "ssli training run " + run_dir + "\n\n";
  out += OptionsSection(options) + "\n";
  out += TerminationSection(run_dir, log) + "\n";
  out += CurvesSection(log) + "\n";
  out += GradientSection(log, &report->max_pretext_norm_outside_a2a) + "\n";
  out += TimeSection(run_dir, log, &report->scenes_per_second);
  if (write_plots) {
    if (!WritePlots(run_dir, log, &report->plots, error)) return false;
    out += "\nPlots\n";
    for (const std::string& p : report->plots) out += "  " + p + "\n";
  }
  std::error_code ec;
  if (std::filesystem::exists(run_dir + "/solver_report.txt", ec)) {
    out += "\nSolver report: " + run_dir + "/solver_report.txt\n";
  }
  return true;
}

}  // namespace ssli::study
