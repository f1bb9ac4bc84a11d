// The Argoverse v1.1 forecasting competition file (argoverse-api
// evaluation/competition_util.generate_forecasting_h5): one HDF5 dataset
// "argoverse_forecasting" of float64, gzip level 9, one row per (sequence,
// mode, step) in sequence order, then mode order, then steps 1..30:
//   [seq_id, x, y, prob]   (or [seq_id, x, y] without probabilities)
// x and y pass through float32 first, exactly as argoverse-api writes them
// (np.float32), so a file from ssli and one from the reference tool hold the
// same numbers; prob is the mode's probability repeated on its 30 rows.
// Coordinates are city coordinates; only the target (AGENT) is submitted.
//
//   std::vector<ssli::metrics::CompetitionForecast> forecasts;
//   if (!ssli::metrics::CompetitionForecastsFromPredictions(predictions, targets, &forecasts,
//   &error) ||
//       !ssli::metrics::WriteArgoverseForecastingH5(forecasts, "out/argoverse_forecasting.h5",
//       &error)) ...
//
// Uses the HDF5 C library, which (Debian's serial build) is not thread-safe:
// call these from one thread at a time.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "metrics/forecast.h"
#include "metrics/predictions_csv.h"

namespace ssli::metrics {

inline constexpr char kArgoverseH5Dataset[] = "argoverse_forecasting";

struct CompetitionForecast {
  int64_t seq_id = 0;                 // the sequence file stem, e.g. 2645
  std::vector<FutureXY> modes;        // >= 1, city coordinates
  std::vector<double> probabilities;  // one per mode, or empty for the 3-column form
};

// Writes the file atomically. Either every forecast has probabilities or
// none does; seq_id magnitudes must stay below 2^53 (exact in float64).
// False with "<path>: <problem>".
bool WriteArgoverseForecastingH5(const std::vector<CompetitionForecast>& forecasts,
                                 const std::string& path, std::string* error);

// Reads such a file back: consecutive rows with one seq_id form one
// forecast, each 30 rows one mode (prob must be constant over a mode).
// Values come back as stored (x, y with float32 precision).
bool ReadArgoverseForecastingH5(const std::string& path,
                                std::vector<CompetitionForecast>* forecasts, std::string* error);

// The forecasts of the target tracks: for each scene of `target_track`
// (scene name -> TRACK_ID of its AGENT) in increasing seq_id, the
// prediction of that track. Scene names must be integers (Argoverse
// sequence ids). False with a message if a name is not an integer or a
// target has no prediction.
bool CompetitionForecastsFromPredictions(const std::vector<TrackPrediction>& predictions,
                                         const std::map<std::string, std::string>& target_track,
                                         std::vector<CompetitionForecast>* forecasts,
                                         std::string* error);

}  // namespace ssli::metrics
