// Output files are written atomically: to a temporary file beside the target, then renamed, so
// an error never leaves a half-written trace or table.
#pragma once

#include <string>
#include <string_view>

namespace eisp {

// Writes `content` to `path` atomically; throws std::runtime_error naming the path on failure.
void write_file_atomic(const std::string& path, std::string_view content);

// Refuses (InputError naming `flag`) an output file that could not be written when the work is
// done: its directory missing or not writable, or the path itself a directory. Commands check
// their output paths before the work, so that a mistyped path costs nothing.
void check_output_file(const std::string& path, const std::string& flag);
// The same for an output directory, which is created on writing: the path, or else its nearest
// existing ancestor, must be a writable directory.
void check_output_dir(const std::string& path, const std::string& flag);

}  // namespace eisp
