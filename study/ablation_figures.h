// The ablation study's qualitative figure (paper Fig. 4): for a few
// interactive validation scenes, four columns -- the ground truth; the
// baseline's predictions; a pretext model's; and the same pretext model's
// with the interacting agents taken out of its input, so that every A2A
// connection between them and the target is cut (solver/scene_edit.h) --
// each with lanes, past, ground truth, the interacting agents in red, and
// the K modes of the target (and its interacting agents, where the network
// saw them), opacity by probability. Each panel's legend lists only what it
// draws.
//
// Scene choice (stated in the figure's caption): the `scenes` curated
// validation scenes where the pretext model's target minFDE_6 improves
// most on the baseline's, then the `scenes / 2` where it worsens most --
// so the figure shows both directions rather than only the good cases.
// Per-scene values come from both runs' eval_val/metrics.json
// (study/ablation_worker.h), the pictures from the scenes' CSV files and map.
//
//   QualitativeFigureOptions options;
//   options.baseline_run = "DIR/runs/baseline/seed1";
//   options.pretext_run = "DIR/runs/dm/seed1";
//   options.val_cache = ...;  options.scene_dir = "data/study/val";  options.map =
//   "data/study/maps"; std::string svg; if (!MakeQualitativeFigure(options, &svg, &error)) ...
#pragma once

#include <string>

namespace ssli::study {

struct QualitativeFigureOptions {
  std::string baseline_run;  // run directories (last.ckpt, eval_val/metrics.json)
  std::string pretext_run;
  std::string baseline_label = "Baseline";
  std::string pretext_label;
  std::string val_cache;  // the cache both were evaluated on
  std::string scene_dir;  // the validation CSV files (<scene>.csv)
  std::string map;        // map file or directory ("" = no lanes)
  int scenes = 4;
};

// The figure as one SVG; false with a message.
bool MakeQualitativeFigure(const QualitativeFigureOptions& options, std::string* svg,
                           std::string* error);

}  // namespace ssli::study
