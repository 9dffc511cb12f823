// The replay page's HTML, CSS and script, kept in C++ so that `eisp replay` needs no data files.
#pragma once

#include <string_view>

namespace eisp::render {

// Contains kReplayDataMarker exactly once, where the page data JSON goes.
std::string_view replay_template();
inline constexpr std::string_view kReplayDataMarker = "/*EISP_REPLAY_DATA*/";

}  // namespace eisp::render
