#include "interact/label_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

namespace ssli::interact {

void LabelReport::AddScene(const SceneLabels& labels) {
  ++scenes_read;
  ++(labels.interactive ? interactive : non_interactive);
  ++intent_hist[static_cast<int>(labels.intent)];
  candidates += static_cast<int64_t>(labels.candidates.size());
  pairs_kept += labels.num_kept;
  pairs_dropped_oncoming += labels.num_dropped_oncoming;
  for (const CandidateLabel& c : labels.candidates) {
    if (!c.kept) continue;
    const PretextLabels& l = c.labels;
    if (l[PretextTask::kClosestDistance].valid)
      ++cd_hist[l[PretextTask::kClosestDistance].class_id()];
    if (l[PretextTask::kDirectionOfMovement].valid)
      ++dm_hist[l[PretextTask::kDirectionOfMovement].class_id()];
    if (l[PretextTask::kTypeOfInteraction].valid)
      ++ti_hist[l[PretextTask::kTypeOfInteraction].class_id()];
    if (l[PretextTask::kRangeGap].valid) {
      ++rg_count;
      rg_sum += l[PretextTask::kRangeGap].value;
      rg_sum_squares += l[PretextTask::kRangeGap].value * l[PretextTask::kRangeGap].value;
    }
  }
}

void LabelReport::AddSkip(const std::string& reason) {
  ++scenes_read;
  ++scenes_skipped[reason];
}

void LabelReport::Merge(const LabelReport& o) {
  scenes_read += o.scenes_read;
  for (const auto& [reason, count] : o.scenes_skipped) scenes_skipped[reason] += count;
  interactive += o.interactive;
  non_interactive += o.non_interactive;
  candidates += o.candidates;
  pairs_kept += o.pairs_kept;
  pairs_dropped_oncoming += o.pairs_dropped_oncoming;
  for (int i = 0; i < kNumIntents; ++i) intent_hist[i] += o.intent_hist[i];
  for (int i = 0; i < kNumCdClasses; ++i) cd_hist[i] += o.cd_hist[i];
  for (int i = 0; i < kNumDmClasses; ++i) dm_hist[i] += o.dm_hist[i];
  for (int i = 0; i < kNumInteractions; ++i) ti_hist[i] += o.ti_hist[i];
  rg_count += o.rg_count;
  rg_sum += o.rg_sum;
  rg_sum_squares += o.rg_sum_squares;
  seconds += o.seconds;
}

int64_t LabelReport::ScenesSkipped() const {
  int64_t n = 0;
  for (const auto& [reason, count] : scenes_skipped) n += count;
  return n;
}

double LabelReport::RgMean() const { return rg_count ? rg_sum / rg_count : 0.0; }

double LabelReport::RgStd() const {
  if (rg_count == 0) return 0.0;
  const double mean = RgMean();
  return std::sqrt(std::max(0.0, rg_sum_squares / rg_count - mean * mean));
}

std::string LabelReport::ToJson() const {
  nlohmann::ordered_json j;
  j["scenes_read"] = scenes_read;
  j["scenes_skipped"] = nlohmann::ordered_json::object();
  for (const auto& [reason, count] : scenes_skipped) j["scenes_skipped"][reason] = count;
  j["interactive"] = interactive;
  j["non_interactive"] = non_interactive;
  j["candidates"] = candidates;
  j["pairs_kept"] = pairs_kept;
  j["pairs_dropped_oncoming"] = pairs_dropped_oncoming;
  auto& intents = j["intent_hist"] = nlohmann::ordered_json::object();
  for (int i = 0; i < kNumIntents; ++i)
    intents[IntentName(static_cast<Intent>(i))] = intent_hist[i];
  auto& cd = j["cd_hist"] = nlohmann::ordered_json::object();
  for (int i = 0; i < kNumCdClasses; ++i) cd[CdClassName(i)] = cd_hist[i];
  auto& dm = j["dm_hist"] = nlohmann::ordered_json::object();
  for (int i = 0; i < kNumDmClasses; ++i) dm[DmClassName(i)] = dm_hist[i];
  auto& ti = j["ti_hist"] = nlohmann::ordered_json::object();
  for (int i = 0; i < kNumInteractions; ++i)
    ti[InteractionName(static_cast<Interaction>(i))] = ti_hist[i];
  j["rg_mean"] = RgMean();
  j["rg_std"] = RgStd();
  j["seconds"] = seconds;
  j["scenes_per_second"] = seconds > 0 ? (scenes_read - ScenesSkipped()) / seconds : 0.0;
  return j.dump(2) + "\n";
}

namespace {

void Line(std::ostringstream& os, const std::string& name, const std::string& value) {
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer), "  %-26s %s\n", name.c_str(), value.c_str());
  os << buffer;
}

std::string Count(int64_t n, int64_t total) {
  char buffer[64];
  if (total > 0)
    std::snprintf(buffer, sizeof(buffer), "%lld (%.1f%%)", (long long)n, 100.0 * n / total);
  else
    std::snprintf(buffer, sizeof(buffer), "%lld", (long long)n);
  return buffer;
}

}  // namespace

std::string LabelReport::SummaryTable() const {
  std::ostringstream os;
  const int64_t labeled = interactive + non_interactive;
  os << "labeling summary\n";
  Line(os, "scenes read", std::to_string(scenes_read));
  Line(os, "scenes skipped", std::to_string(ScenesSkipped()));
  for (const auto& [reason, count] : scenes_skipped) Line(os, "  " + reason, std::to_string(count));
  Line(os, "interactive", Count(interactive, labeled));
  Line(os, "non-interactive", Count(non_interactive, labeled));
  Line(os, "candidates", std::to_string(candidates));
  Line(os, "pairs kept", std::to_string(pairs_kept));
  Line(os, "pairs dropped (oncoming)", std::to_string(pairs_dropped_oncoming));
  os << "intent (scenes)\n";
  for (int i = 0; i < kNumIntents; ++i)
    Line(os, IntentName(static_cast<Intent>(i)), Count(intent_hist[i], labeled));
  os << "CD (kept pairs)\n";
  for (int i = 0; i < kNumCdClasses; ++i) Line(os, CdClassName(i), Count(cd_hist[i], pairs_kept));
  os << "DM (kept pairs)\n";
  for (int i = 0; i < kNumDmClasses; ++i) Line(os, DmClassName(i), Count(dm_hist[i], pairs_kept));
  os << "TI (kept pairs)\n";
  for (int i = 0; i < kNumInteractions; ++i)
    Line(os, InteractionName(static_cast<Interaction>(i)), Count(ti_hist[i], pairs_kept));
  char buffer[96];
  std::snprintf(buffer, sizeof(buffer), "%.3f +- %.3f m (%lld pairs)", RgMean(), RgStd(),
                (long long)rg_count);
  Line(os, "RG", buffer);
  std::snprintf(buffer, sizeof(buffer), "%.2f s (%.0f scenes/s)", seconds,
                seconds > 0 ? labeled / seconds : 0.0);
  Line(os, "time", buffer);
  return os.str();
}

}  // namespace ssli::interact
