// ssli report: what a training run did (study/run_report.h), printed, with
// SVG plots of its curves written into the run directory.
//
//   ssli report runs/rg
#include <iostream>

#include <gflags/gflags.h>

#include "bin/command.h"
#include "study/run_report.h"

DEFINE_bool(report_plots, true, "write the SVG plots (loss_curves.svg, ...) into RUN_DIR");

namespace ssli {
namespace {

int RunReport(const std::vector<std::string>& args) {
  if (args.size() != 1) {
    std::cerr << "usage: ssli report RUN_DIR [--report_plots=false]\n";
    return 2;
  }
  study::RunReport report;
  std::string error;
  if (!study::MakeRunReport(args[0], FLAGS_report_plots, &report, &error)) {
    std::cerr << "ssli report: " << error << "\n";
    return 1;
  }
  std::cout << report.text;
  return 0;
}

}  // namespace
}  // namespace ssli

SSLI_REGISTER_COMMAND(report, "summarise a training run (options, curves, gradients, time, plots)",
                      "", ssli::RunReport);
SSLI_COMMAND_USAGE(report,
                   "ssli report RUN_DIR [--report_plots=false]   (RUN_DIR: `ssli train --out`)");
