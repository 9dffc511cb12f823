#include "commands/output_paths.h"

#include "eisp/input_error.h"
#include "eisp/io/atomic_file.h"
#include "eisp/render/canvas.h"

namespace eisp::cli {

void check_picture_path(const std::string& path, const std::string& flag) {
  try {
    render::image_format_of(path);
  } catch (const InputError& e) {
    throw InputError(flag, e.what());
  }
  check_output_file(path, flag);
}

}  // namespace eisp::cli
