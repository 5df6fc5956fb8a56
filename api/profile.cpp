#include "api/profile.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

namespace pastel {

std::string profile_json(const Placement& placement, const RunReport& report) {
  const auto& placed = placement.devices();
  const auto timings = [&](const std::vector<StageTiming>& list) {
    nlohmann::json entries = nlohmann::json::array();
    for (const auto& stage : list) {
      entries.push_back({{"name", stage.name},
                         {"device", placed[stage.device]->device().name()},
                         {"device_index", stage.device},
                         {"ms", stage.ms()},
                         {"device_ms", stage.device_ms},
                         {"host_ms", stage.host_ms},
                         {"commands", stage.command_ms},
                         {"command_counts", stage.command_count}});
    }
    return entries;
  };
  nlohmann::json device_names = nlohmann::json::array();
  std::size_t compiled = 0, loaded = 0;
  for (auto* runtime : placed) {
    compiled += runtime->programs().compiled();
    loaded += runtime->programs().loaded();
  }
  nlohmann::json trace = nlohmann::json::array();
  const auto lane_name = [&](int lane, const std::string& name) {
    trace.push_back({{"name", "thread_name"}, {"ph", "M"}, {"pid", 1}, {"tid", lane + 1}, {"args", {{"name", name}}}});
  };
  lane_name(TimelineSpan::kHost, "host");
  for (std::size_t d = 0; d < placed.size(); ++d) {
    device_names.push_back(placed[d]->device().name());
    lane_name(static_cast<int>(d), "device " + std::to_string(d) + ": " + placed[d]->device().name());
  }
  for (const auto& span : report.timeline) {
    trace.push_back({{"name", span.stage + ": " + span.command},
                     {"cat", span.stage},
                     {"ph", "X"},
                     {"pid", 1},
                     {"tid", span.lane + 1},
                     {"ts", span.start_us},
                     {"dur", std::max(0.0, span.end_us - span.start_us)}});
  }
  const nlohmann::json document = {{"device", placed[placement.fastest()]->device().name()},
                                   {"devices", device_names},
                                   {"stages", timings(report.stages)},
                                   {"transfers", timings(report.transfers)},
                                   {"total_ms", report.wall_ms},
                                   {"peak_device_bytes", report.peak_device_bytes},
                                   {"programs", {{"compiled", compiled}, {"loaded", loaded}}},
                                   {"displayTimeUnit", "ms"},
                                   {"traceEvents", trace}};
  return document.dump(2) + "\n";
}

}  // namespace pastel
