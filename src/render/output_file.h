// Atomic file output for the renderers: a temporary file beside the target, then a rename, so a
// failure never leaves a half-written picture or page (the same contract as eisp::write_file_atomic).
#pragma once

#include <string>
#include <string_view>

namespace eisp::render {

// Throws std::runtime_error naming the path on failure.
void write_output_file(const std::string& path, std::string_view content);

}  // namespace eisp::render
