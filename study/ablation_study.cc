#include "study/ablation_study.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include <glog/logging.h>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/echo_text.h"
#include "io/output_files.h"
#include "io/progress.h"
#include "study/ablation_curve.h"
#include "study/ablation_figures.h"
#include "study/ablation_tables.h"

extern char** environ;

namespace ssli::study {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::string JoinCommas(const std::vector<std::string>& parts) {
  std::string text;
  for (const std::string& p : parts) text += (text.empty() ? "" : ",") + p;
  return text;
}

std::string Exact(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

}  // namespace

std::vector<std::string> AblationWorkerArguments(const AblationOptions& o, const std::string& key) {
  return {"ssli",
          "ablate",
          "--train=" + o.train_cache,
          "--val=" + o.val_cache,
          "--nonint=" + o.nonint_cache,
          "--out=" + o.out_dir,
          "--variants=" + JoinCommas(o.variants),
          "--seeds=" + std::to_string(o.seeds),
          "--max_steps=" + std::to_string(o.budget_steps),
          "--batch_size=" + std::to_string(o.batch_size),
          "--net_width=" + std::to_string(o.net_width),
          "--lr=" + Exact(o.learning_rate),
          "--lr_decayed=" + Exact(o.decayed_learning_rate),
          "--val_points=" + std::to_string(o.validation_points),
          "--precision=" + o.precision,
          "--a2a_init=" + o.a2a_init,
          "--worker=" + key};
}

namespace {

bool SpawnWorker(const std::vector<std::string>& arguments, const std::string& log_path, pid_t* pid,
                 std::string* error) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> argv;
  for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int rc = posix_spawn(pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    *error = std::string("cannot start a worker: ") + std::strerror(rc);
    return false;
  }
  return true;
}

// The step of a run's latest train_log.jsonl record (0 if none yet).
int64_t LatestStep(const std::string& run_dir) {
  std::ifstream in(run_dir + "/train_log.jsonl", std::ios::ate);
  if (!in) return 0;
  const std::streamoff size = in.tellg();
  in.seekg(std::max<std::streamoff>(0, size - 4096));
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty() && line.back() == '}') last = line;
  const size_t at = last.find("\"step\":");
  return at == std::string::npos ? 0 : std::atoll(last.c_str() + at + 7);
}

// The last non-empty line of a worker's log (its error message, as a rule),
// at most 300 bytes of it, escaped.
std::string LastLogLine(const std::string& path) {
  std::ifstream in(path, std::ios::ate);
  if (!in) return "";
  const std::streamoff size = in.tellg();
  in.seekg(std::max<std::streamoff>(0, size - 4096));
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return io::EscapedExcerpt(last, 300);
}

// plan.json: written by the first invocation, every resuming one must match it.
bool CheckPlan(const AblationOptions& options, std::string* error) {
  const std::string path = options.out_dir + "/plan.json";
  const std::string plan = options.PlanJson();
  if (fs::exists(path)) {
    std::string existing;
    if (!io::ReadFileToString(path, &existing, error)) return false;
    if (existing != plan) {
      *error = path + ": this study was started with other options:\n" + existing + "now:\n" +
               plan + "(use another --out, or the same options)";
      return false;
    }
    return true;
  }
  return io::WriteFileAtomically(path, plan, error) &&
         io::WriteFileAtomically(options.out_dir + "/.gitignore",
                                 "# checkpoints, logs and evaluations; results/ and the tables are "
                                 "the committed record\nruns/\n.lock\n",
                                 error);
}

struct Worker {
  AblationRun run;
  pid_t pid = -1;
  int64_t first_step = 0;
};

// The progress line's run count: "3/6 runs", or "3/6 runs, 2 failed".
std::string RunsNote(int succeeded, int failed, size_t total) {
  return std::to_string(succeeded) + "/" + std::to_string(total) + " runs" +
         (failed > 0 ? ", " + std::to_string(failed) + " failed" : "");
}

// Runs the pending runs, `parallel` at a time; false if any failed. The
// progress counts the steps runs really did: a failed run's planned rest
// is not done.
bool RunPending(const AblationOptions& options, const std::vector<AblationRun>& pending,
                int parallel, std::string* failures) {
  long long total = 0;
  for (const auto& run : pending) total += options.budget_steps - LatestStep(run.run_dir);
  io::ProgressLine progress("ablate", total, "steps", true, ::isatty(STDERR_FILENO) ? 1.0 : 60.0);
  std::vector<Worker> active;
  size_t next = 0;
  long long finished_steps = 0;
  int succeeded = 0, failed = 0;
  bool ok = true;
  while (next < pending.size() || !active.empty()) {
    while (next < pending.size() && static_cast<int>(active.size()) < parallel) {
      Worker w;
      w.run = pending[next++];
      w.first_step = LatestStep(w.run.run_dir);
      std::error_code ec;
      fs::create_directories(w.run.run_dir, ec);
      std::string error;
      if (!SpawnWorker(AblationWorkerArguments(options, w.run.key), w.run.run_dir + "/worker.log",
                       &w.pid, &error)) {
        *failures += w.run.key + ": " + error + "\n";
        ok = false;
        ++failed;
        continue;
      }
      active.push_back(w);
    }
    std::this_thread::sleep_for(std::chrono::seconds(2));
    long long running_steps = 0;
    std::string tail;
    for (size_t i = 0; i < active.size();) {
      int status = 0;
      const pid_t r = waitpid(active[i].pid, &status, WNOHANG);
      if (r == active[i].pid) {
        const bool success =
            WIFEXITED(status) && WEXITSTATUS(status) == 0 && fs::exists(active[i].run.result_path);
        if (!success) {
          ok = false;
          const std::string log = active[i].run.run_dir + "/worker.log";
          const std::string last = LastLogLine(log);
          *failures +=
              active[i].run.key + ": worker " +
              (WIFEXITED(status) ? "exited with code " + std::to_string(WEXITSTATUS(status))
                                 : std::string("was killed")) +
              (last.empty() ? "" : ": " + last) + " (see " + log + ")\n";
          ++failed;
          const int64_t reached = LatestStep(active[i].run.run_dir);
          finished_steps += std::max<int64_t>(0, reached - active[i].first_step);
        } else {
          ++succeeded;
          finished_steps += options.budget_steps - active[i].first_step;
        }
        active.erase(active.begin() + i);
        continue;
      }
      const int64_t step = LatestStep(active[i].run.run_dir);
      running_steps += std::max<int64_t>(0, step - active[i].first_step);
      tail += " " + active[i].run.key + "@" + std::to_string(step);
      ++i;
    }
    progress.Update(finished_steps + running_steps,
                    RunsNote(succeeded, failed, pending.size()) + " |" + tail);
  }
  progress.Finish(finished_steps, RunsNote(succeeded, failed, pending.size()));
  return ok;
}

// The results files present, in plan order.
std::vector<Json> LoadResults(const std::vector<AblationRun>& runs, std::string* error) {
  std::vector<Json> results;
  for (const auto& run : runs) {
    std::string text;
    if (!fs::exists(run.result_path) || !io::ReadFileToString(run.result_path, &text, error))
      continue;
    try {
      results.push_back(Json::parse(text));
    } catch (const std::exception& e) {
      LOG(ERROR) << run.result_path << ": not JSON: " << e.what();
    }
  }
  return results;
}

// The pretext variant with the lowest mean curated minFDE_6 ("" if none).
std::string BestPretextVariant(const AblationTables& tables) {
  std::string best;
  double best_value = 0;
  for (const auto& row : tables.table1["rows"]) {
    if (row["a2a"] != "yes" || row["pretext"] == "none" || !row["minFDE_6"]["mean"].is_number())
      continue;
    const double v = row["minFDE_6"]["mean"].get<double>();
    if (best.empty() || v < best_value) best = row["variant"], best_value = v;
  }
  return best;
}

bool WriteOutputs(const AblationStudyOptions& study, const std::vector<AblationRun>& runs,
                  std::string* error) {
  const AblationOptions& options = study.plan;
  const std::vector<Json> results = LoadResults(runs, error);
  if (results.empty()) {
    *error = options.out_dir + ": no finished run to tabulate";
    return false;
  }
  const AblationTables tables = MakeAblationTables(results);
  Json table1 = tables.table1;
  table1["control"] = tables.control;
  table1["plan"] = Json::parse(options.PlanJson());
  const std::string dir = options.out_dir;
  if (!io::WriteFileAtomically(dir + "/table1.md", tables.table1_markdown, error) ||
      !io::WriteFileAtomically(dir + "/table1.json", table1.dump(2) + "\n", error) ||
      !io::WriteFileAtomically(dir + "/table2.md", tables.table2_markdown, error) ||
      !io::WriteFileAtomically(dir + "/table2.json", tables.table2.dump(2) + "\n", error) ||
      !io::WriteFileAtomically(dir + "/val_curve.svg", LearningCurveSvg(results), error) ||
      (!tables.per_class_markdown.empty() &&
       (!io::WriteFileAtomically(dir + "/per_class.md", tables.per_class_markdown, error) ||
        !io::WriteFileAtomically(dir + "/per_class.json", tables.per_class.dump(2) + "\n",
                                 error))) ||
      (!tables.paired_markdown.empty() &&
       (!io::WriteFileAtomically(dir + "/paired.md", tables.paired_markdown, error) ||
        !io::WriteFileAtomically(dir + "/paired.json", tables.paired.dump(2) + "\n", error)))) {
    return false;
  }
  std::cout << "\n" << tables.table1_markdown << "\n" << tables.table2_markdown << "\n";
  if (!tables.per_class_markdown.empty()) std::cout << tables.per_class_markdown << "\n";
  if (!tables.paired_markdown.empty()) std::cout << tables.paired_markdown << "\n";
  if (tables.control["checked"] == true) {
    std::string seeds;
    for (const auto& s : tables.control["seeds"]) {
      seeds += (seeds.empty() ? "" : ", ") + std::to_string(s["seed"].get<int>());
    }
    std::cout << "stop-gradient control (SPEC §6): no_a2a and no_a2a_all "
              << (tables.control["identical"] == true ? "bit-identical" : "DIFFER") << " on seeds "
              << seeds << "\n";
  }
  std::cout << "wrote " << dir
            << "/table1.md, table1.json, table2.md, table2.json, paired.md, paired.json, "
               "val_curve.svg\n";

  const std::string best = BestPretextVariant(tables);
  if (study.scene_dir.empty() || best.empty() ||
      !fs::exists(dir + "/results/baseline.seed1.json") ||
      !fs::exists(dir + "/results/" + best + ".seed1.json")) {
    std::cout << "qualitative figure: skipped (needs --data, and seed 1 of baseline and of a "
                 "pretext variant)\n";
    return true;
  }
  QualitativeFigureOptions figure;
  figure.baseline_run = dir + "/runs/baseline/seed1";
  figure.pretext_run = dir + "/runs/" + best + "/seed1";
  AblationVariant variant;
  FindAblationVariant(best, &variant);
  figure.pretext_label = variant.label;
  figure.val_cache = options.val_cache;
  figure.scene_dir = study.scene_dir;
  figure.map = study.map;
  figure.scenes = study.figure_scenes;
  std::string svg;
  if (!MakeQualitativeFigure(figure, &svg, error) ||
      !io::WriteFileAtomically(dir + "/qualitative.svg", svg, error)) {
    return false;
  }
  std::cout << "wrote " << dir << "/qualitative.svg (baseline vs " << best << ", seed 1)\n";
  return true;
}

}  // namespace

bool WriteAblationTables(const AblationStudyOptions& study, std::string* error) {
  if (!fs::exists(study.plan.out_dir + "/plan.json")) {
    *error = study.plan.out_dir + ": no study here (no plan.json)";
    return false;
  }
  return CheckPlan(study.plan, error) && WriteOutputs(study, PlanRuns(study.plan), error);
}

bool RunAblationStudy(const AblationStudyOptions& study, std::string* error) {
  const AblationOptions& options = study.plan;
  std::error_code ec;
  fs::create_directories(options.out_dir + "/results", ec);
  if (ec) {
    *error = options.out_dir + ": " + ec.message();
    return false;
  }
  if (!CheckPlan(options, error)) return false;
  // One study process per directory (the lock goes with the process).
  const std::string lock_path = options.out_dir + "/.lock";
  const int lock = ::open(lock_path.c_str(), O_RDWR | O_CREAT, 0644);
  if (lock < 0 || ::flock(lock, LOCK_EX | LOCK_NB) != 0) {
    *error = lock_path + ": another study is running in this directory";
    return false;
  }
  // The tables and results of a study killed mid-write left temporaries
  // (each run's own directory is its trainer's to clean).
  io::RemoveStaleTemporariesIn(options.out_dir);
  io::RemoveStaleTemporariesIn(options.out_dir + "/results");
  const std::vector<AblationRun> runs = PlanRuns(options);
  std::vector<AblationRun> pending;
  for (const auto& run : runs)
    if (!fs::exists(run.result_path)) pending.push_back(run);
  std::cout << "ablation study " << options.out_dir << ": " << runs.size() << " runs ("
            << runs.size() - pending.size() << " done, " << pending.size() << " to run, "
            << study.parallel << " at a time), " << options.budget_steps << " steps of "
            << options.batch_size << " scenes each, width " << options.net_width << std::endl;
  std::string failures;
  const bool all_ran = RunPending(options, pending, study.parallel, &failures);
  const bool written = WriteOutputs(study, runs, error);
  ::close(lock);
  if (!all_ran) *error = "failed runs:\n" + failures + (written ? "" : *error);
  return all_ran && written;
}

}  // namespace ssli::study
