#include "tools/scene_generator.h"

#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <sstream>
#include <thread>

#include <glog/logging.h>
#include <nlohmann/json.hpp>

#include "io/argoverse_csv.h"
#include "io/atomic_directory.h"
#include "io/atomic_file.h"
#include "io/output_files.h"
#include "io/vector_map.h"
#include "tools/random_stream.h"
#include "tools/sumo_incidents.h"
#include "tools/vector_map_prune.h"

namespace ssli::tools {
namespace fs = std::filesystem;
namespace {

// SUMO-made scenes are Argoverse v1.1 scenes (written as its CSVs): its
// horizon, 20 observed + 30 future steps.
constexpr io::Horizon kHorizon = io::kArgoverse1Horizon;
constexpr int kNowStep = kHorizon.now_step();  // 19

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const int s = static_cast<int>(std::lround(seconds));
  std::ostringstream out;
  if (s >= 3600) out << s / 3600 << "h";
  if (s >= 60) out << (s / 60) % 60 << "m";
  out << s % 60 << "s";
  return out.str();
}

// What one run produced, per staged scene.
struct StagedScene {
  std::string staged_csv;  // path in the staging directory
  std::string target_sumo_id;
  double start_time = 0.0;
  bool near = false, left = false, lane_change = false, held = false;
  Eigen::Vector2d target_now = Eigen::Vector2d::Zero();
  int64_t csv_bytes = 0;
};

struct RunPlan {
  NetworkKind network;
  int index = 0;    // within the network
  int ordinal = 0;  // unique per split: network * 1000 + index
  int quota = 0;
  double end_time = 0.0;
  uint64_t seed = 0;
};

struct RunResult {
  GenerateRunReport report;
  SceneCutterStats stats;
  std::vector<StagedScene> scenes;
  bool ok = true;
  std::string error;
};

// Largest-remainder split of `total` by `weights` (ties: earlier first).
std::vector<int> SplitByShares(int total, const std::vector<double>& weights) {
  double sum = 0.0;
  for (double w : weights) sum += w;
  std::vector<int> out(weights.size(), 0);
  std::vector<std::pair<double, int>> remainders;
  int assigned = 0;
  for (size_t i = 0; i < weights.size(); ++i) {
    const double exact = total * weights[i] / sum;
    out[i] = static_cast<int>(std::floor(exact));
    assigned += out[i];
    remainders.push_back({exact - out[i], static_cast<int>(i)});
  }
  std::stable_sort(remainders.begin(), remainders.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (int k = 0; assigned < total; ++k, ++assigned) ++out[remainders[k].second];
  return out;
}

class ProgressPrinter {
 public:
  ProgressPrinter(bool enabled, int target_scenes)
      : enabled_(enabled), target_(target_scenes), tty_(isatty(STDERR_FILENO)) {}

  void Start() {
    if (!enabled_) return;
    start_ = Clock::now();
    thread_ = std::thread([this] { Loop(); });
  }
  void Stop() {
    if (!enabled_) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
    Print(/*final_line=*/true);
  }
  void AddScenes(int n) { scenes_ += n; }
  // The simulated seconds planned in total and those already covered.
  void SetPlanned(double seconds) {
    std::lock_guard<std::mutex> lock(mutex_);
    planned_ = seconds;
  }
  void SetRunning(int ordinal, const std::string& stdout_path) {
    std::lock_guard<std::mutex> lock(mutex_);
    running_[ordinal] = stdout_path;
  }
  void FinishRun(int ordinal, double simulated) {
    std::lock_guard<std::mutex> lock(mutex_);
    running_.erase(ordinal);
    finished_ += simulated;
  }

 private:
  void Loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
      wake_.wait_for(lock, std::chrono::seconds(tty_ ? 1 : 15));
      if (stop_) break;
      lock.unlock();
      Print(false);
      lock.lock();
    }
  }
  void Print(bool final_line) {
    double done = 0.0, planned = 0.0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done = finished_;
      for (const auto& [ordinal, path] : running_)
        done += std::max(0.0, LastLoggedSimulationTime(path));
      planned = planned_;
    }
    const double elapsed = SecondsSince(start_);
    const int scenes = scenes_.load();
    const double fraction = planned > 0 ? std::min(1.0, done / planned) : 0.0;
    const double eta = fraction > 0.02 ? elapsed * (1.0 - fraction) / fraction : -1.0;
    std::ostringstream line;
    line << "[generate] " << scenes << "/" << target_ << " scenes, " << std::fixed
         << std::setprecision(1) << (elapsed > 0 ? scenes / elapsed : 0.0)
         << " scenes/s, simulated " << static_cast<int>(done) << "/" << static_cast<int>(planned)
         << " s, elapsed " << FormatDuration(elapsed);
    if (!final_line) line << ", ETA " << FormatDuration(eta);
    if (tty_)
      std::fprintf(stderr, "\r%-100s%s", line.str().c_str(), final_line ? "\n" : "");
    else
      std::fprintf(stderr, "%s\n", line.str().c_str());
    std::fflush(stderr);
  }

  bool enabled_;
  int target_;
  bool tty_;
  Clock::time_point start_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::atomic<int> scenes_{0};
  double planned_ = 0.0, finished_ = 0.0;
  std::map<int, std::string> running_;
};

RunResult ExecuteRun(const RunPlan& plan, const GenerateOptions& options,
                     const std::string& sumo_home, const std::string& net_path,
                     const std::string& work_root, const std::string& staging_root,
                     ProgressPrinter* progress) {
  RunResult result;
  const auto started = Clock::now();
  GenerateRunReport& report = result.report;
  report.network = plan.network;
  report.index = plan.index;
  report.seed = plan.seed;
  report.quota = plan.quota;
  report.simulated_seconds = plan.end_time;
  const std::string tag =
      std::string(NetworkKindName(plan.network)) + "-" + std::to_string(plan.index);
  const std::string work_dir = work_root + "/" + tag;
  const std::string staging = staging_root + "/" + tag;
  auto fail = [&](const std::string& message) {
    result.ok = false;
    result.error = tag + ": " + message;
    return result;
  };
  std::error_code ec;
  fs::create_directories(staging, ec);
  if (ec) return fail(staging + ": " + ec.message());

  SumoRunOptions run;
  run.net_path = net_path;
  run.work_dir = work_dir;
  run.seed = plan.seed;
  run.end_time = plan.end_time;
  run.step_length = options.cutter.step_length;
  auto demand = options.demand.find(plan.network);
  run.demand = demand != options.demand.end() ? demand->second : DefaultDemand(plan.network);
  if (options.demand_scale != 1.0) run.demand = ScaledDemand(run.demand, options.demand_scale);
  run.types = WithDriverBehaviour(run.types, options.driver);
  run.sumo_home = sumo_home;
  progress->SetRunning(plan.ordinal, work_dir + "/sumo.out");
  SumoRunOutputs outputs;
  std::string error;
  if (!RunSumoSimulation(run, &outputs, &error)) return fail(error);

  IncidentLog incidents;
  if (!ReadCollisionOutput(outputs.collision_path, &incidents, &error) ||
      !ReadTeleportWarnings(outputs.log_path, &incidents, &error)) {
    return fail(error);
  }
  report.collisions = incidents.NumIncidents(IncidentKind::kCollision);
  report.teleports = incidents.NumIncidents(IncidentKind::kTeleport);

  SceneCutterOptions cut = options.cutter;
  cut.city = NetworkCityName(plan.network);
  cut.seed = MixSeed(plan.seed, 0x63757474ULL);
  cut.max_scenes = plan.quota;
  cut.position_noise = options.noise;
  cut.warmup_seconds = options.warmup_seconds;
  cut.track_id_group = plan.ordinal;
  // Runs of one split never share a time span; Argoverse-like absolute
  // times (~3.16e8 s) with a seeded sub-second phase.
  cut.timestamp_origin = 315966000.0 + 200000.0 * static_cast<int>(plan.network) +
                         4000.0 * (plan.index % 50) +
                         RandomStream(MixSeed(plan.seed, 0x74696d65ULL)).Uniform();
  SceneCutter cutter(cut, run.types, &incidents);
  std::ifstream fcd(outputs.fcd_path);
  if (!fcd) return fail(outputs.fcd_path + ": cannot open FCD output");
  FcdReader reader(&fcd, outputs.fcd_path);
  std::string write_error;
  auto emit = [&](CutScene&& scene) {
    StagedScene staged;
    staged.staged_csv = staging + "/" + std::to_string(result.scenes.size()) + ".csv";
    if (!io::WriteArgoverseCsv(scene.scene, staged.staged_csv, &write_error)) return false;
    staged.target_sumo_id = scene.target_sumo_id;
    staged.start_time = scene.start_time;
    staged.near = scene.target_near;
    staged.left = scene.target_left_turn;
    staged.lane_change = scene.target_lane_change;
    staged.held = scene.target_held;
    staged.target_now = scene.scene.target().xy[kNowStep];
    staged.csv_bytes = static_cast<int64_t>(fs::file_size(staged.staged_csv, ec));
    result.scenes.push_back(std::move(staged));
    progress->AddScenes(1);
    return true;
  };
  const bool cut_ok = cutter.Run(&reader, emit, &error);
  fcd.close();
  fs::remove(outputs.fcd_path, ec);  // the big file goes as soon as it is converted
  if (!write_error.empty()) return fail(write_error);
  if (!cut_ok) return fail(error);
  result.stats = cutter.stats();
  report.scenes = static_cast<int>(result.scenes.size());
  report.wall_seconds = SecondsSince(started);
  progress->FinishRun(plan.ordinal, plan.end_time);
  if (!options.keep_work) fs::remove_all(work_dir, ec);
  return result;
}

double SizeRun(int quota, double rate, const GenerateOptions& options) {
  // 15 % headroom for rejections, one window, rounded up to 10 s.
  const double seconds = options.warmup_seconds + 1.15 * quota / rate + 5.0 +
                         options.cutter.bumper.half_window * options.cutter.step_length;
  return 10.0 * std::ceil(seconds / 10.0);
}

}  // namespace

bool GenerateOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    *error = "generate: " + what;
    return false;
  };
  if (out_dir.empty()) return fail("--out must be set");
  if (split.empty() || split.find('/') != std::string::npos || split[0] == '.') {
    return fail("split must be a plain directory name");
  }
  if (networks.empty()) return fail("no networks");
  if (scenes < 1) return fail("--scenes must be >= 1");
  if (jobs < 1) return fail("--threads must be >= 1");
  if (noise < 0.0 || noise > 1.0) return fail("--noise must be in [0, 1] m");
  if (!(demand_scale > 0.0) || demand_scale > 10.0)
    return fail("--demand_scale must be in (0, 10]");
  std::string driver_error;
  if (!driver.IsValid(cutter.step_length, &driver_error)) return fail(driver_error);
  if (max_scenes_per_run < 1 || max_rounds < 1) return fail("run limits must be >= 1");
  if (warmup_seconds < 0.0) return fail("warmup_seconds must be >= 0");
  for (NetworkKind k : networks) {
    auto share = network_shares.find(k);
    if (share != network_shares.end() && !(share->second > 0.0)) return fail("shares must be > 0");
    auto rate = expected_scene_rate.find(k);
    if (rate == expected_scene_rate.end() || !(rate->second > 0.0)) {
      return fail(std::string("no expected scene rate for ") + NetworkKindName(k));
    }
  }
  SceneCutterOptions cut = cutter;
  if (cut.city.empty()) cut.city = "check";
  return cut.IsValid(error) && network.IsValid(error) && map.IsValid(error);
}

std::string GenerateSummary::BriefReport() const {
  std::ostringstream out;
  out << scenes_written << " scenes in " << FormatDuration(wall_seconds) << " (" << std::fixed
      << std::setprecision(2) << ScenesPerSecond() << " scenes/s); " << cutter.BriefReport();
  return out.str();
}

std::string GenerateSummary::FullReport() const {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2);
  out << "scenes written: " << scenes_written << " in " << FormatDuration(wall_seconds) << " ("
      << ScenesPerSecond() << " scenes/s end to end, " << static_cast<int>(simulated_seconds)
      << " simulated s in " << runs.size() << " runs)\n";
  for (const auto& [city, n] : scenes_per_city) {
    out << "  " << city << ": " << n << " scenes";
    auto lanes = map_lanes.find(city);
    if (lanes != map_lanes.end()) out << ", map " << lanes->second << " lanes";
    out << "\n";
  }
  out << "windows: " << cutter.windows << " (" << cutter.windows_without_target
      << " without a target candidate)\n";
  out << "rejected candidate scenes:";
  if (cutter.rejected.empty()) out << " none";
  for (const auto& [reason, n] : cutter.rejected) out << " " << reason << "=" << n;
  out << "\n";
  int collisions = 0, teleports = 0;
  for (const GenerateRunReport& r : runs) collisions += r.collisions, teleports += r.teleports;
  out << "SUMO incidents: " << collisions << " collision records, " << teleports
      << " teleport warnings\n";
  const double n = std::max(1, scenes_written);
  out << "agents per scene: " << cutter.tracks / n << "\n";
  out << "targets: near (another agent within 5 m of the future path) "
      << 100.0 * cutter.targets_near / n << " %, left turn " << 100.0 * cutter.targets_left_turn / n
      << " %, lane change " << 100.0 * cutter.targets_lane_change / n << " %, held by others "
      << 100.0 * cutter.targets_held / n << " %\n";
  const double c = std::max<int64_t>(1, cutter.candidates);
  out << "candidate pool: " << cutter.candidates << " (near " << 100.0 * cutter.candidates_near / c
      << " %, left turn " << 100.0 * cutter.candidates_left_turn / c << " %, lane change "
      << 100.0 * cutter.candidates_lane_change / c << " %, held by others "
      << 100.0 * cutter.candidates_held / c << " %)\n";
  out << "track classes:";
  for (const auto& [name, count] : cutter.track_classes) out << " " << name << "=" << count;
  out << "\ntarget classes:";
  for (const auto& [name, count] : cutter.target_classes) out << " " << name << "=" << count;
  out << "\nscene CSV size: " << (csv_bytes / n) / 1024.0 << " KiB mean, "
      << csv_bytes / (1024.0 * 1024.0) << " MiB total\n";
  return out.str();
}

namespace {

// The directories of one split: DIR/<split> (final_split, the published
// scenes), the split being filled (`split`, a temporary name beside it), DIR/maps,
// the work files DIR/.work/<split> and the staging area <split>/.staging.
// The split is filled under its temporary name and published whole at the
// end (io/atomic_directory.h): a killed or failed run leaves the previous
// split (or none) as it was, never a partial one.
struct SplitDirectories {
  fs::path out, final_split, split, maps, work_root, staging_root;
};

// Whether the file system holding `dir` (or its nearest existing parent) has
// no free block left.
bool FileSystemIsFull(fs::path dir) {
  std::error_code ec;
  while (!dir.empty() && !fs::exists(dir, ec)) dir = dir.parent_path();
  struct statvfs s;
  return !dir.empty() && ::statvfs(dir.c_str(), &s) == 0 && s.f_bavail == 0;
}

std::string ResolveSumoHome(const GenerateOptions& options) {
  if (!options.sumo_home.empty()) return options.sumo_home;
  const char* env = std::getenv("SUMO_HOME");
  return env != nullptr && *env ? env : "/usr/share/sumo";
}

// Creates the split's directories (the published split is replaced only at
// the end). False for a non-empty split without `overwrite` or a directory
// that cannot be made.
bool PrepareSplitDirectories(const GenerateOptions& options, SplitDirectories* dirs,
                             std::string* error) {
  dirs->out = fs::absolute(options.out_dir);
  dirs->final_split = dirs->out / options.split;
  dirs->split = io::TemporaryPathFor(dirs->final_split.string());
  dirs->maps = dirs->out / "maps";
  dirs->work_root = dirs->out / ".work" / options.split;
  dirs->staging_root = dirs->split / ".staging";
  std::error_code ec;
  if (fs::exists(dirs->final_split) && !fs::is_empty(dirs->final_split) && !options.overwrite) {
    *error =
        dirs->final_split.string() + ": exists and is not empty (remove it or pass --overwrite)";
    return false;
  }
  io::RemoveStaleTemporaryFiles(dirs->final_split.string());
  io::RemoveStaleTemporaryFiles(dirs->final_split.string() + ".old");
  fs::remove_all(dirs->split, ec);
  fs::remove_all(dirs->work_root, ec);
  for (const fs::path& dir : {dirs->split, dirs->maps, dirs->work_root, dirs->staging_root}) {
    fs::create_directories(dir, ec);
    if (ec) {
      *error = dir.string() + ": cannot create directory: " + ec.message();
      return false;
    }
  }
  return true;
}

// One SUMO network and its Argoverse vector map.
struct BuiltNetwork {
  std::string net_path;
  io::VectorMap map;
  std::vector<SumoLaneMapping> lane_mappings;
};

// The selected networks in AllNetworkKinds() order.
std::vector<NetworkKind> SelectedNetworks(const GenerateOptions& options) {
  std::vector<NetworkKind> kinds;
  for (NetworkKind k : AllNetworkKinds())
    if (std::find(options.networks.begin(), options.networks.end(), k) != options.networks.end())
      kinds.push_back(k);
  return kinds;
}

bool BuildNetworks(const std::vector<NetworkKind>& kinds, const GenerateOptions& options,
                   const std::string& sumo_home, const fs::path& work_root,
                   std::map<NetworkKind, BuiltNetwork>* networks, std::string* error) {
  NetworkOptions network_options = options.network;
  network_options.sumo_home = sumo_home;
  for (NetworkKind k : kinds) {
    BuiltNetwork& built = (*networks)[k];
    if (!BuildSumoNetwork(k, network_options,
                          (work_root / ("net-" + std::string(NetworkKindName(k)))).string(),
                          &built.net_path, error)) {
      return false;
    }
    if (!ConvertSumoNetToVectorMap(built.net_path, options.map, NetworkCityName(k), &built.map,
                                   &built.lane_mappings, error)) {
      return false;
    }
  }
  return true;
}

// Runs the simulations, round after round: each round plans runs for the
// scenes still missing per network (sized with the latest measured scene
// rate), executes them `jobs` at a time, longest first, and counts what
// they made. The results come back in completion-independent order.
class SimulationRounds {
 public:
  SimulationRounds(const GenerateOptions& options, const std::vector<NetworkKind>& kinds,
                   const std::string& sumo_home,
                   const std::map<NetworkKind, BuiltNetwork>& networks,
                   const SplitDirectories& dirs, ProgressPrinter* progress)
      : options_(options),
        kinds_(kinds),
        sumo_home_(sumo_home),
        networks_(networks),
        dirs_(dirs),
        progress_(progress) {
    std::vector<double> weights;
    for (NetworkKind k : kinds) {
      auto share = options.network_shares.find(k);
      weights.push_back(share != options.network_shares.end() ? share->second : 1.0);
    }
    const std::vector<int> split_quota = SplitByShares(options.scenes, weights);
    for (size_t i = 0; i < kinds.size(); ++i) {
      quota_[kinds[i]] = split_quota[i];
      rate_[kinds[i]] = options.expected_scene_rate.at(kinds[i]);
    }
  }

  // False with the first failed run's message.
  bool Run(std::vector<RunResult>* results, std::string* error) {
    for (int round = 0; round < options_.max_rounds; ++round) {
      const std::vector<RunPlan> plans = PlanRound();
      if (plans.empty()) break;
      progress_->SetPlanned(planned_seconds_);
      if (!ExecuteRound(plans, results, error)) return false;
    }
    return true;
  }

  // Networks that got fewer scenes than their quota, logged.
  void WarnShortNetworks() const {
    for (NetworkKind k : kinds_) {
      if (made(k) < quota_.at(k)) {
        LOG(WARNING) << NetworkKindName(k) << ": " << made(k) << " of " << quota_.at(k)
                     << " scenes after " << options_.max_rounds << " rounds";
      }
    }
  }

 private:
  int made(NetworkKind k) const {
    auto it = made_.find(k);
    return it == made_.end() ? 0 : it->second;
  }

  std::vector<RunPlan> PlanRound() {
    std::vector<RunPlan> plans;
    for (NetworkKind k : kinds_) {
      const int need = quota_[k] - made_[k];
      if (need <= 0) continue;
      const int runs = (need + options_.max_scenes_per_run - 1) / options_.max_scenes_per_run;
      for (int r = 0; r < runs; ++r) {
        RunPlan plan;
        plan.network = k;
        plan.index = next_index_[k]++;
        plan.ordinal = static_cast<int>(k) * 1000 + plan.index;
        plan.quota = need / runs + (r < need % runs ? 1 : 0);
        plan.end_time = SizeRun(plan.quota, rate_[k], options_);
        plan.seed = MixSeed(MixSeed(options_.seed, static_cast<uint64_t>(k) + 1),
                            static_cast<uint64_t>(plan.index));
        planned_seconds_ += plan.end_time;
        plans.push_back(plan);
      }
    }
    return plans;
  }

  bool ExecuteRound(const std::vector<RunPlan>& plans, std::vector<RunResult>* results,
                    std::string* error) {
    // Longest runs first keeps both workers busy to the end.
    std::vector<size_t> order(plans.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return plans[a].end_time > plans[b].end_time; });
    std::vector<RunResult> round_results(plans.size());
    for (RunResult& r : round_results) r.ok = false;  // until it has run
    std::atomic<size_t> next{0};
    std::atomic<bool> failed{false};
    auto worker = [&] {
      for (size_t i; !failed && (i = next++) < order.size();) {
        const RunPlan& plan = plans[order[i]];
        round_results[order[i]] =
            ExecuteRun(plan, options_, sumo_home_, networks_.at(plan.network).net_path,
                       dirs_.work_root.string(), dirs_.staging_root.string(), progress_);
        if (!round_results[order[i]].ok) failed = true;
      }
    };
    std::vector<std::thread> workers;
    const int threads = std::min<int>(options_.jobs, static_cast<int>(plans.size()));
    for (int t = 0; t < threads; ++t) workers.emplace_back(worker);
    for (std::thread& t : workers) t.join();
    for (size_t i = 0; i < plans.size(); ++i) {
      RunResult& r = round_results[i];
      if (!r.ok && !r.error.empty()) {
        *error = r.error;
        return false;
      }
      if (!r.ok) continue;  // not started because another run failed
      made_[plans[i].network] += r.report.scenes;
      // Measured rate for sizing top-up runs.
      const double usable = plans[i].end_time - options_.warmup_seconds;
      if (r.report.scenes > 0 && r.report.scenes < plans[i].quota && usable > 0) {
        rate_[plans[i].network] = std::max(0.05, r.report.scenes / usable);
      }
      results->push_back(std::move(r));
    }
    if (failed) {
      *error = "a run failed";
      return false;
    }
    return true;
  }

  const GenerateOptions& options_;
  const std::vector<NetworkKind>& kinds_;
  const std::string& sumo_home_;
  const std::map<NetworkKind, BuiltNetwork>& networks_;
  const SplitDirectories& dirs_;
  ProgressPrinter* progress_;
  std::map<NetworkKind, int> quota_, made_, next_index_;
  std::map<NetworkKind, double> rate_;
  double planned_seconds_ = 0.0;
};

// Moves the staged scenes of `results` to their final names 1..N in
// (network, run, window) order, each .classes side file before its CSV
// (a CSV in the split always has its classes beside it, even if the
// process dies between the moves). Fills the summary's scene counts, the
// index entries and, per network, the area around the scenes' targets
// (for pruned maps).
bool PublishScenes(std::vector<RunResult> results, const GenerateOptions& options,
                   const fs::path& split_dir, GenerateSummary* summary, nlohmann::json* scene_list,
                   std::map<NetworkKind, std::vector<io::Box2d>>* used_area, std::string* error) {
  std::stable_sort(results.begin(), results.end(), [](const RunResult& a, const RunResult& b) {
    if (a.report.network != b.report.network) return a.report.network < b.report.network;
    return a.report.index < b.report.index;
  });
  *scene_list = nlohmann::json::array();
  std::error_code ec;
  int number = 0;
  for (const RunResult& r : results) {
    summary->runs.push_back(r.report);
    summary->cutter.Merge(r.stats);
    summary->simulated_seconds += r.report.simulated_seconds;
    const std::string city = NetworkCityName(r.report.network);
    for (const StagedScene& s : r.scenes) {
      ++number;
      const std::string stem = std::to_string(number);
      const fs::path csv = split_dir / (stem + ".csv");
      const fs::path staged_classes = fs::path(s.staged_csv).replace_extension(".classes");
      if (fs::exists(staged_classes)) {
        const fs::path classes = split_dir / (stem + ".classes");
        fs::rename(staged_classes, classes, ec);
        if (ec) {
          *error = staged_classes.string() + ": cannot move to " + classes.string() + ": " +
                   ec.message();
          return false;
        }
      }
      fs::rename(s.staged_csv, csv, ec);
      if (ec) {
        *error = s.staged_csv + ": cannot move to " + csv.string() + ": " + ec.message();
        return false;
      }
      summary->csv_bytes += s.csv_bytes;
      ++summary->scenes_per_city[city];
      const double m = options.prune_margin;
      (*used_area)[r.report.network].push_back(
          io::Box2d{s.target_now.array() - m, s.target_now.array() + m});
      scene_list->push_back({{"file", stem + ".csv"},
                             {"city", city},
                             {"map", "../maps/" + city + ".xml"},
                             {"network", NetworkKindName(r.report.network)},
                             {"run", r.report.index},
                             {"start_time", s.start_time},
                             {"target_sumo_id", s.target_sumo_id},
                             {"target_near", s.near},
                             {"target_left_turn", s.left},
                             {"target_lane_change", s.lane_change},
                             {"target_held", s.held}});
    }
  }
  summary->scenes_written = number;
  return true;
}

// DIR/maps/<CITY>.xml and <CITY>.lanes.csv of each network, pruned to the
// scenes' areas with `prune_maps`.
bool WriteMaps(const std::vector<NetworkKind>& kinds,
               const std::map<NetworkKind, BuiltNetwork>& networks,
               const std::map<NetworkKind, std::vector<io::Box2d>>& used_area,
               const GenerateOptions& options, const fs::path& maps_dir, GenerateSummary* summary,
               std::string* error) {
  for (NetworkKind k : kinds) {
    const std::string city = NetworkCityName(k);
    const BuiltNetwork& built = networks.at(k);
    auto area = used_area.find(k);
    io::VectorMap map =
        options.prune_maps
            ? PruneVectorMap(built.map,
                             area != used_area.end() ? area->second : std::vector<io::Box2d>())
            : built.map;
    summary->map_lanes[city] = map.NumLanes();
    if (!io::WriteVectorMapXml(map, (maps_dir / (city + ".xml")).string(), error)) return false;
    std::vector<SumoLaneMapping> kept;
    for (const SumoLaneMapping& m : built.lane_mappings)
      if (map.IndexOf(m.lane_id) >= 0) kept.push_back(m);
    if (!WriteLaneMappingCsv(kept, (maps_dir / (city + ".lanes.csv")).string(), error))
      return false;
  }
  return true;
}

// DIR/<split>/scenes.json: the options that made the split, its runs, its
// scenes and the summary.
bool WriteSceneIndex(const GenerateOptions& options, const GenerateSummary& summary,
                     nlohmann::json scene_list, const fs::path& split_dir, std::string* error) {
  nlohmann::json index;
  index["split"] = options.split;
  index["seed"] = options.seed;
  index["noise"] = options.noise;
  if (!options.driver.IsDefault()) {  // absent for SUMO's drivers: older indexes keep their bytes
    index["driver"] = {{"imperfection", options.driver.imperfection},
                       {"reaction_time_s", options.driver.reaction_time}};
  }
  index["map_lookup"] =
      "maps/<CITY_NAME>.xml, relative to the data set root (the parent of this directory)";
  nlohmann::json runs = nlohmann::json::array();
  for (const GenerateRunReport& r : summary.runs) {
    runs.push_back({{"network", NetworkKindName(r.network)},
                    {"index", r.index},
                    {"seed", r.seed},
                    {"simulated_seconds", r.simulated_seconds},
                    {"quota", r.quota},
                    {"scenes", r.scenes},
                    {"collision_records", r.collisions},
                    {"teleport_warnings", r.teleports}});
  }
  index["runs"] = runs;
  index["scenes"] = std::move(scene_list);
  index["summary"] = {{"scenes", summary.scenes_written},
                      {"rejected", summary.cutter.rejected},
                      {"windows", summary.cutter.windows},
                      {"windows_without_target", summary.cutter.windows_without_target},
                      {"targets_near", summary.cutter.targets_near},
                      {"targets_left_turn", summary.cutter.targets_left_turn},
                      {"targets_lane_change", summary.cutter.targets_lane_change},
                      {"targets_held", summary.cutter.targets_held},
                      {"tracks", summary.cutter.tracks},
                      {"track_classes", summary.cutter.track_classes},
                      {"target_classes", summary.cutter.target_classes},
                      {"simulated_seconds", summary.simulated_seconds}};
  return io::WriteFileAtomically((split_dir / "scenes.json").string(), index.dump(1) + "\n", error);
}

// Whatever happens, the split being filled and (unless asked to keep them)
// the work files do not outlive GenerateScenes.
struct WorkCleanup {
  fs::path staged_split, work, work_parent;
  bool keep_work;
  std::string* error;  // non-empty at the end = failed
  ~WorkCleanup() {
    // SUMO's tools do not all fail on a short write: a truncated network
    // or FCD file then shows up as a parse error. Name the cause while the
    // disk is still full.
    if (!error->empty() && FileSystemIsFull(work_parent))
      *error += " (" + work_parent.parent_path().string() + ": No space left on device)";
    std::error_code ec;
    fs::remove_all(staged_split, ec);  // gone already once published
    if (keep_work) return;
    fs::remove_all(work, ec);
    if (fs::is_empty(work_parent, ec)) fs::remove(work_parent, ec);
  }
};

}  // namespace

// The stages in order: directories, networks and maps, simulations,
// scenes published under their final names, maps, the index.
bool GenerateScenes(const GenerateOptions& options, GenerateSummary* summary, std::string* error) {
  error->clear();  // non-empty at the end = failed (WorkCleanup)
  if (!options.IsValid(error)) return false;
  const auto started = Clock::now();
  *summary = GenerateSummary();
  const std::string sumo_home = ResolveSumoHome(options);
  SplitDirectories dirs;
  if (!PrepareSplitDirectories(options, &dirs, error)) return false;
  const WorkCleanup cleanup{dirs.split, dirs.work_root, dirs.out / ".work", options.keep_work,
                            error};

  const std::vector<NetworkKind> kinds = SelectedNetworks(options);
  std::map<NetworkKind, BuiltNetwork> networks;
  if (!BuildNetworks(kinds, options, sumo_home, dirs.work_root, &networks, error)) return false;

  ProgressPrinter progress(options.progress, options.scenes);
  progress.Start();
  SimulationRounds rounds(options, kinds, sumo_home, networks, dirs, &progress);
  std::vector<RunResult> results;
  const bool simulated = rounds.Run(&results, error);
  progress.Stop();
  if (!simulated) return false;

  nlohmann::json scene_list;
  std::map<NetworkKind, std::vector<io::Box2d>> used_area;
  if (!PublishScenes(std::move(results), options, dirs.split, summary, &scene_list, &used_area,
                     error) ||
      !WriteMaps(kinds, networks, used_area, options, dirs.maps, summary, error)) {
    return false;
  }
  summary->wall_seconds = SecondsSince(started);
  if (!WriteSceneIndex(options, *summary, std::move(scene_list), dirs.split, error)) return false;
  std::error_code ec;
  fs::remove_all(dirs.staging_root, ec);
  if (!io::PublishDirectory(dirs.split.string(), dirs.final_split.string(), error)) return false;
  rounds.WarnShortNetworks();
  return true;
}

}  // namespace ssli::tools
