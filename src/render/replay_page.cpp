// Builds the self-contained replay page (see replay_page.h).
#include "eisp/render/replay_page.h"

#include <cstdio>
#include <stdexcept>
#include <utility>

#include "eisp/render/colour_map.h"
#include "eisp/render/sha256.h"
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

std::string replay_page_policy() {
  // Nothing but this page's own style and script may run, and nothing is fetched: an element
  // injected through a missed text write could neither run a handler nor call home.
  return "default-src 'none'; script-src '" + csp_hash_source(replay_script()) + "'; style-src '" +
         csp_hash_source(replay_style()) + "'; base-uri 'none'; form-action 'none'";
}

std::string build_replay_page(const Trace& trace) {
  std::string data = replay_page_data(trace).dump();
  // '<' occurs in JSON only inside strings, where \u003c means the same; so no symbol (such as
  // "</script>" or "<!--<script>") can end or re-open the data block.
  for (std::size_t at = data.find('<'); at != std::string::npos; at = data.find('<', at + 6))
    data.replace(at, 1, "\\u003c");
  // The markers are looked for in the template only, never in what replaces them.
  const std::string_view page = replay_template();
  const std::pair<std::string_view, std::string> parts[] = {{kReplayCspMarker, replay_page_policy()},
                                                            {kReplayStyleMarker, std::string(replay_style())},
                                                            {kReplayDataMarker, std::move(data)},
                                                            {kReplayScriptMarker, std::string(replay_script())}};
  std::string out;
  std::size_t from = 0;
  for (const auto& [marker, text] : parts) {
    const std::size_t at = page.find(marker, from);
    if (at == std::string_view::npos) throw std::logic_error("replay template lacks a marker");
    out.append(page.substr(from, at - from)).append(text);
    from = at + marker.size();
  }
  return out.append(page.substr(from));
}

void write_replay_page(const Trace& trace, const std::string& path) {
  write_output_file(path, build_replay_page(trace));
}

}  // namespace eisp::render
