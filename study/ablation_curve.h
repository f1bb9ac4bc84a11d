// The ablation study's learning curves: validation minFDE_6 (curated
// validation scenes) against training steps, one line per variant, the
// mean over its seeds at each validated step (steps every seed reached),
// from the runs' results files' "curve" (study/ablation_worker.h).
//
//   std::string svg = LearningCurveSvg(results);
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/svg_plot.h"

namespace ssli::study {

// One series per variant, in first-appearance order.
std::vector<PlotSeries> LearningCurves(const std::vector<nlohmann::ordered_json>& results);

std::string LearningCurveSvg(const std::vector<nlohmann::ordered_json>& results);

}  // namespace ssli::study
