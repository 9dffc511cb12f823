// The replay page's HTML, CSS and script, kept in C++ so that `eisp replay` needs no data files.
#pragma once

#include <string_view>

namespace eisp::render {

// The page, with each of these markers exactly once and in this order: where the
// Content-Security-Policy goes, the style sheet, the page data JSON and the script.
std::string_view replay_template();
inline constexpr std::string_view kReplayCspMarker = "/*EISP_CSP*/";
inline constexpr std::string_view kReplayStyleMarker = "/*EISP_STYLE*/";
inline constexpr std::string_view kReplayDataMarker = "/*EISP_REPLAY_DATA*/";
inline constexpr std::string_view kReplayScriptMarker = "/*EISP_SCRIPT*/";
// The contents of the page's <style> and <script> elements, byte for byte as the browser hashes
// them for the policy.
std::string_view replay_style();
std::string_view replay_script();

}  // namespace eisp::render
