// ssli signal: is there interaction signal in the data? The share of
// targets whose future departs from free flow while another agent is near,
// and how much a free-flow forecast gains from the others' true futures
// (interact/interaction_signal.h). No network, no map.
//
//   ssli signal --data=data/study/val [--out=signal.json]
//
// Unreadable scenes are skipped and counted; the first few messages are
// printed.
#include <iostream>

#include <gflags/gflags.h>

#include "bin/command.h"
#include "bin/common_flags.h"
#include "interact/interaction_signal.h"
#include "io/argoverse_csv.h"
#include "io/atomic_file.h"
#include "io/cache_builder.h"

namespace ssli {
namespace {

constexpr int kMaxMessages = 5;

int RunSignal(const std::vector<std::string>&) {
  std::string error;
  const std::vector<std::string> files = io::ListSceneFiles(FLAGS_data, &error);
  if (files.empty()) {
    std::cerr << "ssli signal: " << (error.empty() ? FLAGS_data + ": no .csv scenes" : error)
              << " (--data=DIR)\n";
    return 2;
  }
  interact::InteractionSignalOptions options;
  if (!options.IsValid(&error)) {
    std::cerr << "ssli signal: " << error << "\n";
    return 2;
  }
  interact::InteractionSignalAccumulator accumulator(options);
  int skipped = 0;
  for (const std::string& file : files) {
    io::Scene scene;
    if (!io::ReadArgoverseCsv(file, &scene, &error)) {
      if (skipped++ < kMaxMessages) std::cerr << "skipped: " << error << "\n";
      continue;
    }
    accumulator.Add(scene);
  }
  const interact::InteractionSignalSummary summary = accumulator.Summary();
  std::cout << summary.Table();
  if (skipped > 0) std::cout << skipped << " unreadable scenes skipped\n";
  if (!FLAGS_out.empty() && !io::WriteFileAtomically(FLAGS_out, summary.ToJson(), &error)) {
    std::cerr << "ssli signal: " << error << "\n";
    return 1;
  }
  return 0;
}

}  // namespace
}  // namespace ssli

SSLI_REGISTER_COMMAND(signal,
                      "interaction signal of raw scenes: free-flow departures, leader oracle",
                      "data,out", ssli::RunSignal);
