// `eisp replay`: one self-contained HTML page (no network, no CDN) that replays a mission step
// by step: heat map, plan, robot, energies, serviced targets, and per-cell details on hover.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "eisp/render/trace.h"

namespace eisp::render {

// What the page's script reads: the trace as given plus the view the C++ side fixes (grid size,
// D, start, goal, targets and the heat-map colour scale, so the page and the pictures agree).
nlohmann::json replay_page_data(const Trace& trace);
// The page's Content-Security-Policy: only its own inline style and script (by SHA-256 hash),
// no network, no base URL, no form targets.
std::string replay_page_policy();
std::string build_replay_page(const Trace& trace);
// Writes the page atomically; throws std::runtime_error on I/O failure.
void write_replay_page(const Trace& trace, const std::string& path);

}  // namespace eisp::render
