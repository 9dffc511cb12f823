// Scratch folders of a test binary under the temporary directory: made fresh, removed when the
// binary exits (whatever its tests asserted).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace eisp::test {

// A fresh empty folder <tmp>/<prefix>_<pid>_<name>: the pid keeps concurrent runs of the suite
// (parallel ctest, two build trees) apart.
inline std::filesystem::path scratch_dir(const std::string& prefix, const std::string& name) {
  struct Made {
    std::vector<std::filesystem::path> dirs;
    ~Made() {
      std::error_code ignored;  // (a folder already gone is fine)
      for (const auto& dir : dirs) std::filesystem::remove_all(dir, ignored);
    }
  };
  static Made made;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  made.dirs.push_back(dir);
  return dir;
}

}  // namespace eisp::test
