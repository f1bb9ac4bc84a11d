// ssli audit: score a predictions.csv against the ground truth of Argoverse
// CSV scenes and list what every metric counted (metrics/audit.h).
//
//   ssli audit --predictions=out/predictions.csv --data=val/ --out=out/audit
//       [--map=maps/] [--audit_label]
#include <iostream>

#include <gflags/gflags.h>

#include "bin/command.h"
#include "bin/common_flags.h"
#include "metrics/audit.h"

DEFINE_int32(audit_worst, 10, "length of the worst-scenes lists; their scenes get SVG pictures");
DEFINE_bool(audit_pictures, true, "write svg/<scene>.svg for the worst scenes");
DEFINE_double(audit_miss_threshold, 2.0, "miss threshold of MR, metres (SPEC §7)");
DEFINE_double(audit_cam_distance, 2.0, "d_CAM, metres (SPEC §7)");
DEFINE_bool(audit_label, false,
            "label the scenes (SPEC §2-§4, from the CSVs and --map) for the interactive metrics "
            "and a per-pair explanation");

namespace ssli {
namespace {

int RunAuditCommand(const std::vector<std::string>&) {
  metrics::AuditOptions options;
  options.predictions_path = FLAGS_predictions;
  options.data_path = FLAGS_data;
  options.map_path = FLAGS_map;
  options.out_dir = FLAGS_out.empty() ? "audit" : FLAGS_out;
  options.worst_scenes = FLAGS_audit_worst;
  options.pictures = FLAGS_audit_pictures;
  options.miss_threshold = FLAGS_audit_miss_threshold;
  options.cam_distance = FLAGS_audit_cam_distance;
  options.label_scenes = FLAGS_audit_label;
  std::string error;
  if (!options.IsValid(&error)) {
    std::cerr << "ssli audit: " << error << "\n";
    return 2;
  }
  metrics::AuditSummary summary;
  if (!metrics::RunAudit(options, &summary, &error)) {
    std::cerr << "ssli audit: " << error << "\n";
    return 1;
  }
  std::cout << summary.BriefReport();
  return 0;
}

}  // namespace
}  // namespace ssli

SSLI_REGISTER_COMMAND(audit, "score a predictions.csv against CSV scenes and list every CAM event",
                      "data,map,out,predictions", ssli::RunAuditCommand);
SSLI_COMMAND_USAGE(audit, "ssli audit --predictions=FILE.csv --data=DIR [--map=...] [--out=audit]");
SSLI_COMMAND_FLAG(audit, data, "",
                  "the scenes the predictions are scored against: a directory of Argoverse v1 "
                  "<scene>.csv files, or one such file");
SSLI_COMMAND_FLAG(audit, predictions, "",
                  "the predictions.csv to audit (scene,track,mode,prob,step,x,y; city "
                  "coordinates), e.g. `ssli eval`'s OUT/predictions.csv");
SSLI_COMMAND_FLAG(audit, out, "audit",
                  "output directory: audit_report.json, metrics.json, summary.txt, report.html, "
                  "svg/");
