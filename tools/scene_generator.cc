#include "tools/scene_generator.h"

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
#include "io/atomic_file.h"
#include "io/vector_map.h"
#include "tools/random_stream.h"
#include "tools/sumo_incidents.h"
#include "tools/vector_map_prune.h"

namespace ssli {
namespace fs = std::filesystem;
namespace {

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
  bool near = false, left = false, lane_change = false;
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
      for (const auto& [ordinal, path] : running_) done += std::max(0.0, LastLoggedSimulationTime(path));
      planned = planned_;
    }
    const double elapsed = SecondsSince(start_);
    const int scenes = scenes_.load();
    const double fraction = planned > 0 ? std::min(1.0, done / planned) : 0.0;
    const double eta = fraction > 0.02 ? elapsed * (1.0 - fraction) / fraction : -1.0;
    std::ostringstream line;
    line << "[generate] " << scenes << "/" << target_ << " scenes, "
         << std::fixed << std::setprecision(1) << (elapsed > 0 ? scenes / elapsed : 0.0)
         << " scenes/s, simulated " << static_cast<int>(done) << "/" << static_cast<int>(planned)
         << " s, elapsed " << FormatDuration(elapsed);
    if (!final_line) line << ", ETA " << FormatDuration(eta);
    if (tty_) std::fprintf(stderr, "\r%-100s%s", line.str().c_str(), final_line ? "\n" : "");
    else std::fprintf(stderr, "%s\n", line.str().c_str());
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
  const std::string tag = std::string(NetworkKindName(plan.network)) + "-" + std::to_string(plan.index);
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
    if (!WriteArgoverseCsv(scene.scene, staged.staged_csv, &write_error)) return false;
    staged.target_sumo_id = scene.target_sumo_id;
    staged.start_time = scene.start_time;
    staged.near = scene.target_near;
    staged.left = scene.target_left_turn;
    staged.lane_change = scene.target_lane_change;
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
  out << scenes_written << " scenes in " << FormatDuration(wall_seconds) << " ("
      << std::fixed << std::setprecision(2) << ScenesPerSecond() << " scenes/s); "
      << cutter.BriefReport();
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
      << " %, lane change " << 100.0 * cutter.targets_lane_change / n << " %\n";
  const double c = std::max<int64_t>(1, cutter.candidates);
  out << "candidate pool: " << cutter.candidates << " (near " << 100.0 * cutter.candidates_near / c
      << " %, left turn " << 100.0 * cutter.candidates_left_turn / c << " %, lane change "
      << 100.0 * cutter.candidates_lane_change / c << " %)\n";
  out << "track classes:";
  for (const auto& [name, count] : cutter.track_classes) out << " " << name << "=" << count;
  out << "\ntarget classes:";
  for (const auto& [name, count] : cutter.target_classes) out << " " << name << "=" << count;
  out << "\nscene CSV size: " << (csv_bytes / n) / 1024.0 << " KiB mean, "
      << csv_bytes / (1024.0 * 1024.0) << " MiB total\n";
  return out.str();
}

bool GenerateScenes(const GenerateOptions& options, GenerateSummary* summary, std::string* error) {
  if (!options.IsValid(error)) return false;
  const auto started = Clock::now();
  *summary = GenerateSummary();
  std::string sumo_home = options.sumo_home;
  if (sumo_home.empty()) {
    const char* env = std::getenv("SUMO_HOME");
    sumo_home = env != nullptr && *env ? env : "/usr/share/sumo";
  }
  NetworkOptions network_options = options.network;
  network_options.sumo_home = sumo_home;

  const fs::path out_dir = fs::absolute(options.out_dir);
  const fs::path split_dir = out_dir / options.split;
  const fs::path maps_dir = out_dir / "maps";
  const fs::path work_root = out_dir / ".work" / options.split;
  const fs::path staging_root = split_dir / ".staging";
  std::error_code ec;
  if (fs::exists(split_dir) && !fs::is_empty(split_dir)) {
    if (!options.overwrite) {
      *error = split_dir.string() + ": exists and is not empty (remove it or pass --overwrite)";
      return false;
    }
    fs::remove_all(split_dir, ec);
  }
  fs::remove_all(work_root, ec);
  for (const fs::path& dir : {split_dir, maps_dir, work_root, staging_root}) {
    fs::create_directories(dir, ec);
    if (ec) {
      *error = dir.string() + ": cannot create directory: " + ec.message();
      return false;
    }
  }
  // Whatever happens, staged scenes and (unless asked to keep them) the
  // work files do not outlive the call.
  struct Cleanup {
    fs::path staging, work, work_parent;
    bool keep_work;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(staging, ec);
      if (keep_work) return;
      fs::remove_all(work, ec);
      if (fs::is_empty(work_parent, ec)) fs::remove(work_parent, ec);
    }
  } cleanup{staging_root, work_root, out_dir / ".work", options.keep_work};

  // Networks and their maps.
  std::vector<NetworkKind> kinds;
  for (NetworkKind k : AllNetworkKinds())
    if (std::find(options.networks.begin(), options.networks.end(), k) != options.networks.end())
      kinds.push_back(k);
  std::map<NetworkKind, std::string> net_paths;
  std::map<NetworkKind, VectorMap> maps;
  std::map<NetworkKind, std::vector<SumoLaneMapping>> lane_mappings;
  for (NetworkKind k : kinds) {
    std::string net_path;
    if (!BuildSumoNetwork(k, network_options, (work_root / ("net-" + std::string(NetworkKindName(k)))).string(),
                          &net_path, error)) {
      return false;
    }
    net_paths[k] = net_path;
    if (!ConvertSumoNetToVectorMap(net_path, options.map, NetworkCityName(k), &maps[k],
                                   &lane_mappings[k], error)) {
      return false;
    }
  }

  // Scene quotas per network.
  std::vector<double> weights;
  for (NetworkKind k : kinds) {
    auto share = options.network_shares.find(k);
    weights.push_back(share != options.network_shares.end() ? share->second : 1.0);
  }
  const std::vector<int> split_quota = SplitByShares(options.scenes, weights);
  std::map<NetworkKind, int> quota, made, next_index;
  std::map<NetworkKind, double> rate;
  for (size_t i = 0; i < kinds.size(); ++i) {
    quota[kinds[i]] = split_quota[i];
    rate[kinds[i]] = options.expected_scene_rate.at(kinds[i]);
  }

  ProgressPrinter progress(options.progress, options.scenes);
  progress.Start();
  std::vector<RunResult> results;
  double planned_seconds = 0.0;
  for (int round = 0; round < options.max_rounds; ++round) {
    std::vector<RunPlan> plans;
    for (NetworkKind k : kinds) {
      const int need = quota[k] - made[k];
      if (need <= 0) continue;
      const int runs = (need + options.max_scenes_per_run - 1) / options.max_scenes_per_run;
      for (int r = 0; r < runs; ++r) {
        RunPlan plan;
        plan.network = k;
        plan.index = next_index[k]++;
        plan.ordinal = static_cast<int>(k) * 1000 + plan.index;
        plan.quota = need / runs + (r < need % runs ? 1 : 0);
        plan.end_time = SizeRun(plan.quota, rate[k], options);
        plan.seed = MixSeed(MixSeed(options.seed, static_cast<uint64_t>(k) + 1),
                            static_cast<uint64_t>(plan.index));
        planned_seconds += plan.end_time;
        plans.push_back(plan);
      }
    }
    if (plans.empty()) break;
    progress.SetPlanned(planned_seconds);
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
        round_results[order[i]] = ExecuteRun(plan, options, sumo_home, net_paths[plan.network],
                                             work_root.string(), staging_root.string(), &progress);
        if (!round_results[order[i]].ok) failed = true;
      }
    };
    std::vector<std::thread> workers;
    const int threads = std::min<int>(options.jobs, static_cast<int>(plans.size()));
    for (int t = 0; t < threads; ++t) workers.emplace_back(worker);
    for (std::thread& t : workers) t.join();
    for (size_t i = 0; i < plans.size(); ++i) {
      RunResult& r = round_results[i];
      if (!r.ok && !r.error.empty()) {
        progress.Stop();
        *error = r.error;
        return false;
      }
      if (!r.ok) continue;  // not started because another run failed
      made[plans[i].network] += r.report.scenes;
      // Measured rate for sizing top-up runs.
      const double usable = plans[i].end_time - options.warmup_seconds;
      if (r.report.scenes > 0 && r.report.scenes < plans[i].quota && usable > 0) {
        rate[plans[i].network] = std::max(0.05, r.report.scenes / usable);
      }
      results.push_back(std::move(r));
    }
    if (failed) {
      progress.Stop();
      *error = "a run failed";
      return false;
    }
  }
  progress.Stop();

  // Final names in (network, run, window) order.
  std::stable_sort(results.begin(), results.end(), [](const RunResult& a, const RunResult& b) {
    if (a.report.network != b.report.network) return a.report.network < b.report.network;
    return a.report.index < b.report.index;
  });
  nlohmann::json index;
  index["split"] = options.split;
  index["seed"] = options.seed;
  index["noise"] = options.noise;
  index["map_lookup"] = "maps/<CITY_NAME>.xml, relative to the data set root (the parent of this directory)";
  nlohmann::json scene_list = nlohmann::json::array();
  std::map<NetworkKind, std::vector<Box2d>> used_area;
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
      // The side file first, the CSV last: a CSV in the split always has
      // its classes beside it, even if the process dies between the moves.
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
      used_area[r.report.network].push_back(
          Box2d{s.target_now.array() - m, s.target_now.array() + m});
      scene_list.push_back({{"file", stem + ".csv"},
                            {"city", city},
                            {"map", "../maps/" + city + ".xml"},
                            {"network", NetworkKindName(r.report.network)},
                            {"run", r.report.index},
                            {"start_time", s.start_time},
                            {"target_sumo_id", s.target_sumo_id},
                            {"target_near", s.near},
                            {"target_left_turn", s.left},
                            {"target_lane_change", s.lane_change}});
    }
  }
  summary->scenes_written = number;

  // Maps.
  for (NetworkKind k : kinds) {
    const std::string city = NetworkCityName(k);
    VectorMap map = options.prune_maps ? PruneVectorMap(maps[k], used_area[k]) : maps[k];
    summary->map_lanes[city] = map.NumLanes();
    if (!WriteVectorMapXml(map, (maps_dir / (city + ".xml")).string(), error)) return false;
    std::vector<SumoLaneMapping> kept;
    for (const SumoLaneMapping& m : lane_mappings[k])
      if (map.IndexOf(m.lane_id) >= 0) kept.push_back(m);
    if (!WriteLaneMappingCsv(kept, (maps_dir / (city + ".lanes.csv")).string(), error)) return false;
  }

  summary->wall_seconds = SecondsSince(started);
  nlohmann::json runs = nlohmann::json::array();
  for (const GenerateRunReport& r : summary->runs) {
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
  index["scenes"] = scene_list;
  index["summary"] = {{"scenes", summary->scenes_written},
                      {"rejected", summary->cutter.rejected},
                      {"windows", summary->cutter.windows},
                      {"windows_without_target", summary->cutter.windows_without_target},
                      {"targets_near", summary->cutter.targets_near},
                      {"targets_left_turn", summary->cutter.targets_left_turn},
                      {"targets_lane_change", summary->cutter.targets_lane_change},
                      {"tracks", summary->cutter.tracks},
                      {"track_classes", summary->cutter.track_classes},
                      {"target_classes", summary->cutter.target_classes},
                      {"simulated_seconds", summary->simulated_seconds}};
  if (!WriteFileAtomically((split_dir / "scenes.json").string(), index.dump(1) + "\n", error)) {
    return false;
  }
  for (NetworkKind k : kinds) {
    if (made[k] < quota[k]) {
      LOG(WARNING) << NetworkKindName(k) << ": " << made[k] << " of " << quota[k]
                   << " scenes after " << options.max_rounds << " rounds";
    }
  }
  return true;
}

}  // namespace ssli
