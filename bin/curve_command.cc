// ssli curve: the picture and table of scripts/interaction_curve's records
// (study/interaction_curve.h): one line per variant, width and seed, a
// validation metric over scene passes.
//
//   ssli curve --data=results/interaction_curve_held12_lt2 --out=curve.svg [--metric=minFDE_6]
#include <iostream>

#include <gflags/gflags.h>

#include "bin/command.h"
#include "bin/common_flags.h"
#include "io/atomic_file.h"
#include "study/interaction_curve.h"

DEFINE_string(metric, "minFDE_6", "the validation metric drawn (a key of the records' \"val\")");

namespace ssli {
namespace {

int RunCurve(const std::vector<std::string>&) {
  if (FLAGS_data.empty()) {
    std::cerr << "ssli curve: --data=DIR (the records of scripts/interaction_curve) is required\n";
    return 2;
  }
  std::string error;
  std::vector<study::CurvePoint> points;
  if (!study::ReadCurveRecords(FLAGS_data, &points, &error)) {
    std::cerr << "ssli curve: " << error << "\n";
    return 1;
  }
  const study::LinePlot plot = study::CurvePlot(points, FLAGS_metric);
  if (plot.series.empty()) {
    std::cerr << "ssli curve: no record in " << FLAGS_data << " has val." << FLAGS_metric << "\n";
    return 1;
  }
  std::cout << study::CurveTable(points, FLAGS_metric);
  if (!FLAGS_out.empty() && !io::WriteFileAtomically(FLAGS_out, plot.ToSvg(), &error)) {
    std::cerr << "ssli curve: " << error << "\n";
    return 1;
  }
  return 0;
}

}  // namespace
}  // namespace ssli

SSLI_REGISTER_COMMAND(curve, "picture and table of scripts/interaction_curve's records", "data,out",
                      ssli::RunCurve);
SSLI_COMMAND_FLAG(curve, data, "", "directory of the curve's records (RESULTS of the script)");
SSLI_COMMAND_FLAG(curve, out, "", "write the picture here (SVG); empty: the table only");
