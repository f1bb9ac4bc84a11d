#include "tools/sumo_network.h"

#include <filesystem>

#include "tools/arterial_network.h"
#include "tools/subprocess.h"
#include "tools/turn_bay_jogs.h"

namespace ssli::tools {
namespace {

// Junction settings shared by every build and re-build (SUMO_NOTES.md).
std::vector<std::string> JunctionOptions() {
  return {"--internal-junctions.vehicle-width",
          "2.6",
          "--junctions.internal-link-detail",
          "20",
          "--no-turnarounds",
          "true"};
}

std::vector<std::string> PedestrianOptions() {
  return {"--sidewalks.guess", "true", "--crossings.guess", "true"};
}

void Append(std::vector<std::string>* to, const std::vector<std::string>& more) {
  to->insert(to->end(), more.begin(), more.end());
}

}  // namespace

const std::vector<NetworkKind>& AllNetworkKinds() {
  static const std::vector<NetworkKind> kinds = {NetworkKind::kGrid, NetworkKind::kPriority,
                                                 NetworkKind::kArterial};
  return kinds;
}

const char* NetworkKindName(NetworkKind kind) {
  switch (kind) {
    case NetworkKind::kGrid:
      return "grid";
    case NetworkKind::kPriority:
      return "priority";
    case NetworkKind::kArterial:
      return "arterial";
  }
  return "grid";
}

std::string NetworkCityName(NetworkKind kind) {
  switch (kind) {
    case NetworkKind::kGrid:
      return "SUMO_GRID";
    case NetworkKind::kPriority:
      return "SUMO_PRIORITY";
    case NetworkKind::kArterial:
      return "SUMO_ARTERIAL";
  }
  return "SUMO_GRID";
}

bool ParseNetworkKind(const std::string& name, NetworkKind* kind) {
  for (NetworkKind k : AllNetworkKinds()) {
    if (name == NetworkKindName(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

bool NetworkOptions::IsValid(std::string* error) const {
  if (grid_junctions < 2) {
    *error = "network options: grid_junctions must be >= 2";
    return false;
  }
  if (!(grid_block >= 100.0)) {
    *error = "network options: grid_block must be >= 100 m (room for the turn bays)";
    return false;
  }
  return true;
}

bool BuildSumoNetwork(NetworkKind kind, const NetworkOptions& options, const std::string& work_dir,
                      std::string* net_path, std::string* error) {
  if (!options.IsValid(error)) return false;
  std::error_code ec;
  std::filesystem::create_directories(work_dir, ec);
  if (ec) {
    *error = work_dir + ": cannot create directory: " + ec.message();
    return false;
  }
  SubprocessOptions run;
  run.working_dir = work_dir;
  run.log_path = work_dir + "/commands.log";
  run.environment = {{"SUMO_HOME", options.sumo_home}};
  const std::string name = NetworkKindName(kind);
  const std::string raw = name + ".raw.net.xml";

  std::vector<std::string> build;
  switch (kind) {
    case NetworkKind::kGrid:
      build = {"netgenerate",
               "--grid",
               "--grid.number",
               std::to_string(options.grid_junctions),
               "--grid.length",
               std::to_string(options.grid_block),
               "--grid.attach-length",
               "100",
               "--default.lanenumber",
               "2",
               "--turn-lanes",
               "1",
               "--turn-lanes.length",
               "100",
               "--default-junction-type",
               "traffic_light"};
      break;
    case NetworkKind::kPriority:
      // Degree-3/4 junctions 120-260 m apart; random lane counts (1-2) and
      // priorities (1-3) give major/minor roads.
      build = {"netgenerate",
               "--rand",
               "--seed",
               std::to_string(options.priority_net_seed),
               "--rand.iterations",
               "40",
               "--rand.min-distance",
               "120",
               "--rand.max-distance",
               "260",
               "--rand.min-angle",
               "60",
               "--rand.connectivity",
               "0.95",
               "--rand.neighbor-dist1",
               "0",
               "--rand.neighbor-dist2",
               "0",
               "--rand.neighbor-dist3",
               "5",
               "--rand.neighbor-dist4",
               "10",
               "--rand.neighbor-dist5",
               "0",
               "--rand.neighbor-dist6",
               "0",
               "--default.lanenumber",
               "2",
               "--random-lanenumber",
               "true",
               "--default.priority",
               "3",
               "--random-priority",
               "true",
               "--turn-lanes",
               "1",
               "--turn-lanes.length",
               "80",
               "--default-junction-type",
               "priority"};
      break;
    case NetworkKind::kArterial:
      if (!WriteArterialPlainXml(work_dir + "/arterial", error)) return false;
      build = {"netconvert",       "--node-files",       "arterial.nod.xml", "--edge-files",
               "arterial.edg.xml", "--connection-files", "arterial.con.xml"};
      break;
  }
  Append(&build, PedestrianOptions());
  Append(&build, JunctionOptions());
  Append(&build, {"--output-file", raw});
  if (!RunSubprocess(build, run, error)) return false;

  int deleted = 0;
  if (!WriteTurnBayJogDeletions(work_dir + "/" + raw, work_dir + "/jogs.con.xml", &deleted,
                                error)) {
    return false;
  }
  std::vector<std::string> rebuild = {"netconvert", "--sumo-net-file", raw, "--connection-files",
                                      "jogs.con.xml"};
  Append(&rebuild, JunctionOptions());
  Append(&rebuild, {"--output-file", name + ".net.xml"});
  if (!RunSubprocess(rebuild, run, error)) return false;
  *net_path = work_dir + "/" + name + ".net.xml";
  return true;
}

}  // namespace ssli::tools
