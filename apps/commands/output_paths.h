// Output paths of the subcommands, checked before the work that fills them (a mistyped path
// costs nothing): see eisp::check_output_file / check_output_dir.
#pragma once

#include <string>

namespace eisp::cli {

// A picture file (--plot): ends in .png or .svg and can be written; InputError naming `flag`.
void check_picture_path(const std::string& path, const std::string& flag);

}  // namespace eisp::cli
