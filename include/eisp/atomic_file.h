// Output files are written atomically: to a temporary file beside the target, then renamed, so
// an error never leaves a half-written trace or table.
#pragma once

#include <string>
#include <string_view>

namespace eisp {

// Writes `content` to `path` atomically; throws std::runtime_error naming the path on failure.
void write_file_atomic(const std::string& path, std::string_view content);

}  // namespace eisp
