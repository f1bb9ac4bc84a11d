#include "solver/train_log.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include <glog/logging.h>

#include "io/atomic_file.h"
#include "solver/training_summary.h"

namespace ssli::solver {
namespace {

// JSON has no NaN / Inf: non-finite values become null.
nlohmann::ordered_json Number(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

nlohmann::ordered_json IterationRecordToJson(const IterationRecord& r,
                                             const std::vector<std::string>& term_names,
                                             const std::vector<std::string>& block_names) {
  nlohmann::ordered_json j;
  j["step"] = r.iteration;
  j["epoch"] = r.epoch;
  j["batch"] = r.batch_in_epoch;
  j["batch_size"] = r.batch_size;
  j["accepted"] = r.accepted;
  j["loss"] = Number(r.loss);
  nlohmann::ordered_json terms = nlohmann::ordered_json::object();
  for (size_t t = 0; t < term_names.size() && t < r.terms.size(); ++t) {
    terms[term_names[t]] = Number(r.terms[t]);
  }
  j["terms"] = std::move(terms);
  j["grad_norm"] = Number(r.gradient_norm);
  nlohmann::ordered_json blocks = nlohmann::ordered_json::object();
  for (size_t b = 0; b < block_names.size() && b < r.block_gradient_norms.size(); ++b) {
    blocks[block_names[b]] = Number(r.block_gradient_norms[b]);
  }
  j["grad_norm_blocks"] = std::move(blocks);
  if (!r.extra_gradient_norms.empty()) {
    nlohmann::ordered_json extra = nlohmann::ordered_json::object();
    for (const NamedValue& v : r.extra_gradient_norms) extra[v.name] = Number(v.value);
    j["extra_grad_norms"] = std::move(extra);
  }
  j["learning_rate"] = r.learning_rate;
  j["time"] = {{"data", r.times.data},
               {"forward", r.times.forward},
               {"backward", r.times.backward},
               {"update", r.times.update},
               {"iteration", r.iteration_seconds}};
  return j;
}

TrainLogWriter::~TrainLogWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

bool TrainLogWriter::Open(const std::string& path, int64_t keep_through_step, std::string* error) {
  CHECK(file_ == nullptr) << "TrainLogWriter opened twice";
  path_ = path;
  std::string kept;
  if (keep_through_step >= 0) {
    std::string old;
    std::error_code exists_error;
    if (std::filesystem::exists(path, exists_error)) {
      if (!io::ReadFileToString(path, &old, error)) return false;
      std::istringstream lines(old);
      std::string line;
      int line_number = 0;
      while (std::getline(lines, line)) {
        ++line_number;
        if (line.empty()) continue;
        const nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
        const bool last = lines.peek() == std::char_traits<char>::eof();
        if (!j.is_object() || !j.contains("step") || !j["step"].is_number_integer()) {
          if (last) break;  // torn final write
          *error = path + ":" + std::to_string(line_number) + ": not a train-log record";
          return false;
        }
        if (j["step"].get<int64_t>() <= keep_through_step) kept += line + "\n";
      }
    }
  }
  if (!io::WriteFileAtomically(path, kept, error)) return false;
  file_ = std::fopen(path.c_str(), "a");
  if (file_ == nullptr) {
    *error = path + ": cannot open for appending: " + std::strerror(errno);
    return false;
  }
  return true;
}

bool TrainLogWriter::Append(const nlohmann::ordered_json& record, std::string* error) {
  CHECK(file_ != nullptr) << "TrainLogWriter::Append before Open";
  const std::string line = record.dump() + "\n";
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0) {
    *error = path_ + ": cannot write: " + std::strerror(errno);
    return false;
  }
  return true;
}

TrainLogCallback::TrainLogCallback(TrainLogWriter* writer, int64_t every_n_iterations,
                                   Decorator decorate, Force force)
    : writer_(writer),
      every_n_(every_n_iterations),
      decorate_(std::move(decorate)),
      force_(std::move(force)) {
  CHECK(writer_ != nullptr);
  CHECK_GE(every_n_, 1);
}

CallbackReturnType TrainLogCallback::operator()(const IterationContext& context) {
  const IterationRecord& r = context.record;
  if (r.iteration % every_n_ != 0 && r.accepted && !r.end_of_epoch &&
      !(force_ && force_(context))) {
    return CallbackReturnType::kContinue;
  }
  nlohmann::ordered_json j =
      IterationRecordToJson(r, context.summary.term_names, context.summary.block_names);
  if (decorate_) decorate_(context, &j);
  std::string error;
  if (!writer_->Append(j, &error)) {
    *context.message = "cannot write the train log: " + error;
    return CallbackReturnType::kAbort;
  }
  return CallbackReturnType::kContinue;
}

}  // namespace ssli::solver
