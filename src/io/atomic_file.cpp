#include "eisp/io/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "eisp/input_error.h"

namespace eisp {

void write_file_atomic(const std::string& path, std::string_view content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  // Hidden temporary beside the target, so the rename stays on one file system.
  std::string name = target.filename().string();
  name.insert(0, 1, '.');
  name.append(".tmp.").append(std::to_string(::getpid()));
  const fs::path temp = target.parent_path() / name;
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ignored;
      fs::remove(temp, ignored);
      throw std::runtime_error(path + ": write failed");
    }
  }
  std::error_code ec;
  fs::rename(temp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw std::runtime_error(path + ": cannot rename into place: " + ec.message());
  }
}

namespace {

namespace fs = std::filesystem;

// `dir` (an existing path) is a directory this process may create files in.
void require_writable_dir(const fs::path& dir, const std::string& path, const std::string& flag) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(flag, path + ": " + dir.string() + " is not a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(flag, path + ": cannot write in the directory " + dir.string());
}

}  // namespace

void check_output_file(const std::string& path, const std::string& flag) {
  std::error_code ec;
  const fs::path target(path);
  if (fs::is_directory(target, ec)) throw InputError(flag, path + ": is a directory, not a file");
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!fs::exists(dir, ec)) throw InputError(flag, path + ": the directory " + dir.string() + " does not exist");
  require_writable_dir(dir, path, flag);
}

void check_output_dir(const std::string& path, const std::string& flag) {
  std::error_code ec;
  fs::path dir = fs::absolute(fs::path(path), ec);
  while (!fs::exists(dir, ec) && dir.has_parent_path() && dir.parent_path() != dir) dir = dir.parent_path();
  require_writable_dir(dir, path, flag);
}

}  // namespace eisp
