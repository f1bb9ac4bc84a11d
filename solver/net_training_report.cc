#include "solver/net_training_report.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace ssli::solver {

std::string NetTrainingReport(const NetTrainingOptions& options, const NetTrainingResult& result) {
  std::ostringstream out;
  if (result.already_complete) {
    out << "run            " << options.run_dir << " is complete (" << result.completed_steps
        << " steps): nothing to do, nothing changed (raise --epochs or --max_steps to "
           "train further)\n";
    return out.str();
  }
  out << "training set   " << result.train.ToString() << "\n";
  if (result.val.scenes > 0) out << "validation set " << result.val.ToString() << "\n";
  out << result.summary.BriefReport() << "\n";
  if (result.lbfgs_memory_restarted) {
    out << "note           resumed LBFGS run: a fresh Ceres solve from last.ckpt's parameters; "
           "its LBFGS memory (curvature pairs) is not checkpointed and restarts\n";
  }
  if (result.last_validation.count > 0) {
    out << "validation     " << result.last_validation.ToString() << "\n";
  }
  char line[512];
  std::snprintf(line, sizeof line,
                "throughput     %.2f scenes/s (%s, %d shards per batch, %lld parameters)\n",
                result.scenes_per_second, result.parallel.c_str(), result.total_shards,
                static_cast<long long>(result.num_parameters));
  out << line;
  if (result.communication_seconds > 0) {
    const size_t steps = std::max<size_t>(1, result.summary.records.size());
    std::snprintf(line, sizeof line,
                  "communication  %.3f s (%.1f ms per step, of which %.1f ms gradient sum not "
                  "hidden by backward; %.1f MB sent per step by rank 0)\n",
                  result.communication_seconds, 1e3 * result.communication_seconds / steps,
                  1e3 * result.gradient_sum_seconds / steps, result.bytes_sent / 1e6 / steps);
    out << line;
  }
  out << "run            " << options.run_dir
      << " (last.ckpt, best.ckpt, train_log.jsonl, solver_report.txt; `ssli report "
      << options.run_dir << "`)\n";
  return out.str();
}

}  // namespace ssli::solver
