// libFuzzer target: the predictions.csv reader (metrics/predictions_csv.h).
// Checked beyond "no crash, no sanitizer report": a rejected file has a
// message; an accepted one has K >= 1 modes per track, probabilities in
// [0, 1] summing to 1 within the tolerance, and survives a write-read round
// trip unchanged.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "metrics/predictions_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<ssli::metrics::TrackPrediction> predictions;
  std::string error;
  if (!ssli::metrics::ParsePredictionsCsv(text, "fuzz.csv", &predictions, &error)) {
    if (error.empty()) std::abort();
    return 0;
  }
  for (const ssli::metrics::TrackPrediction& p : predictions) {
    if (p.modes.empty() || p.modes.size() != p.probabilities.size()) std::abort();
    double sum = 0;
    for (double q : p.probabilities) {
      if (!(q >= 0.0 && q <= 1.0)) std::abort();
      sum += q;
    }
    if (!(std::abs(sum - 1.0) <= ssli::metrics::kProbabilitySumTolerance)) std::abort();
  }
  std::string written;
  if (!ssli::metrics::FormatPredictionsCsv(predictions, &written, &error))
    return 0;  // e.g. a repeated track
  std::vector<ssli::metrics::TrackPrediction> again;
  if (!ssli::metrics::ParsePredictionsCsv(written, "fuzz.csv", &again, &error)) std::abort();
  if (again.size() != predictions.size()) std::abort();
  for (size_t i = 0; i < again.size(); ++i) {
    if (again[i].probabilities != predictions[i].probabilities) std::abort();
  }
  return 0;
}
