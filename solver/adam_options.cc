#include "solver/adam_options.h"

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

namespace ssli::solver {
namespace {

template <typename T>
bool Fail(const char* field, T value, const char* requirement, std::string* error) {
  std::ostringstream s;
  s << "AdamOptions." << field << " = " << value << ": " << requirement;
  *error = s.str();
  return false;
}

}  // namespace

bool AdamOptions::IsValid(std::string* error) const {
  if (!(std::isfinite(learning_rate) && learning_rate > 0)) {
    return Fail("learning_rate", learning_rate, "must be finite and > 0", error);
  }
  if (!(std::isfinite(decayed_learning_rate) && decayed_learning_rate > 0)) {
    return Fail("decayed_learning_rate", decayed_learning_rate, "must be finite and > 0", error);
  }
  if (decay_at_iteration < -1) {
    return Fail("decay_at_iteration", decay_at_iteration, "must be >= 0, or -1 (never)", error);
  }
  if (decay_at_epoch < -1) {
    return Fail("decay_at_epoch", decay_at_epoch, "must be >= 0, or -1 (never)", error);
  }
  if (!(beta1 >= 0 && beta1 < 1)) return Fail("beta1", beta1, "must be in [0, 1)", error);
  if (!(beta2 >= 0 && beta2 < 1)) return Fail("beta2", beta2, "must be in [0, 1)", error);
  if (!(std::isfinite(epsilon) && epsilon > 0)) {
    return Fail("epsilon", epsilon, "must be finite and > 0", error);
  }
  if (batch_size < 1) return Fail("batch_size", batch_size, "must be >= 1", error);
  if (max_epochs < 1) return Fail("max_epochs", max_epochs, "must be >= 1", error);
  if (max_iterations < -1) {
    return Fail("max_iterations", max_iterations, "must be >= 0, or -1 (no limit)", error);
  }
  if (max_consecutive_nonfinite < 1) {
    return Fail("max_consecutive_nonfinite", max_consecutive_nonfinite, "must be >= 1", error);
  }
  for (size_t i = 0; i < callbacks.size(); ++i) {
    if (callbacks[i] == nullptr) return Fail("callbacks", i, "entry is null", error);
  }
  return true;
}

std::string AdamOptionsToJson(const AdamOptions& o) {
  nlohmann::ordered_json j;
  j["learning_rate"] = o.learning_rate;
  j["decayed_learning_rate"] = o.decayed_learning_rate;
  j["decay_at_iteration"] = o.decay_at_iteration;
  j["decay_at_epoch"] = o.decay_at_epoch;
  j["beta1"] = o.beta1;
  j["beta2"] = o.beta2;
  j["epsilon"] = o.epsilon;
  j["batch_size"] = o.batch_size;
  j["drop_last_batch"] = o.drop_last_batch;
  j["shuffle"] = o.shuffle;
  j["seed"] = o.seed;
  j["max_epochs"] = o.max_epochs;
  j["max_iterations"] = o.max_iterations;
  j["max_consecutive_nonfinite"] = o.max_consecutive_nonfinite;
  return j.dump();
}

bool AdamOptionsFromJson(const std::string& json, AdamOptions* o, std::string* error) {
  const nlohmann::json j = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) {
    *error = "AdamOptions JSON: not a JSON object";
    return false;
  }
  try {
    auto get = [&j](const char* key, auto* field) {
      if (j.contains(key)) *field = j.at(key).get<std::remove_pointer_t<decltype(field)>>();
    };
    get("learning_rate", &o->learning_rate);
    get("decayed_learning_rate", &o->decayed_learning_rate);
    get("decay_at_iteration", &o->decay_at_iteration);
    get("decay_at_epoch", &o->decay_at_epoch);
    get("beta1", &o->beta1);
    get("beta2", &o->beta2);
    get("epsilon", &o->epsilon);
    get("batch_size", &o->batch_size);
    get("drop_last_batch", &o->drop_last_batch);
    get("shuffle", &o->shuffle);
    get("seed", &o->seed);
    get("max_epochs", &o->max_epochs);
    get("max_iterations", &o->max_iterations);
    get("max_consecutive_nonfinite", &o->max_consecutive_nonfinite);
  } catch (const nlohmann::json::exception& e) {
    *error = std::string("AdamOptions JSON: ") + e.what();
    return false;
  }
  return true;
}

}  // namespace ssli::solver
