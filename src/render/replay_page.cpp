// Builds the self-contained replay page (see replay_page.h).
#include "eisp/render/replay_page.h"

#include <cstdio>
#include <stdexcept>

#include "eisp/render/colour_map.h"
#include "eisp/render/step_panel.h"
#include "output_file.h"
#include "replay_template.h"

namespace eisp::render {
namespace {

std::string hex(Rgb c) {
  char buf[8];
  auto byte = [](double v) { return static_cast<int>(v * 255 + 0.5); };
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", byte(c.r), byte(c.g), byte(c.b));
  return buf;
}

nlohmann::json cell_json(GridCell c) {
  return nlohmann::json::array({c.row, c.col});
}

}  // namespace

nlohmann::json replay_page_data(const Trace& trace) {
  const RewardColourScale scale = mission_colour_scale(trace);
  nlohmann::json stops = nlohmann::json::array();
  for (const auto& s : RewardColourScale::positive_stops())
    stops.push_back(nlohmann::json::array({s.at, hex(s.colour)}));
  nlohmann::json targets = nlohmann::json::object();
  for (const auto& [name, t] : trace.targets)
    targets[name] = {{"reward", t.reward}, {"service_energy", t.service_energy}, {"mark", target_mark(trace, name)}};
  nlohmann::json view = {{"rows", trace.rows},
                         {"cols", trace.cols},
                         {"D", trace.D},
                         {"start", cell_json(trace.start)},
                         {"goal", cell_json(trace.goal)},
                         {"targets", targets},
                         {"colour",
                          {{"vmin", scale.vmin()},
                           {"vmax", scale.vmax()},
                           {"positive", stops},
                           {"negative_near_zero", hex(RewardColourScale::negative_near_zero())},
                           {"negative_at_min", hex(RewardColourScale::negative_at_min())}}}};
  return {{"view", view}, {"trace", trace.json}};
}

std::string build_replay_page(const Trace& trace) {
  std::string data = replay_page_data(trace).dump();
  // "</" may only occur inside JSON strings, where "<\/" means the same; this keeps a symbol
  // such as "</script>" from ending the data block early.
  for (std::size_t at = data.find("</"); at != std::string::npos; at = data.find("</", at + 3))
    data.replace(at, 2, "<\\/");
  std::string page(replay_template());
  const std::size_t at = page.find(kReplayDataMarker);
  if (at == std::string::npos) throw std::logic_error("replay template lacks its data marker");
  page.replace(at, kReplayDataMarker.size(), data);
  return page;
}

void write_replay_page(const Trace& trace, const std::string& path) {
  write_output_file(path, build_replay_page(trace));
}

}  // namespace eisp::render
