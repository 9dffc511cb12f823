// Runs the eisp binary for end-to-end tests: exit code, stdout and stderr.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace eisp::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `EISP_BINARY args` through the shell; stderr goes to a temporary file.
inline CommandResult run_eisp(const std::string& args) {
  const auto err_path = std::filesystem::temp_directory_path() /
                        ("eisp_test_err_" + std::to_string(::getpid()) + "_" + std::to_string(std::rand()));
  const std::string cmd = std::string(EISP_BINARY) + " " + args + " 2>" + err_path.string();
  CommandResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = read_text(err_path.string());
  std::filesystem::remove(err_path);
  return r;
}

}  // namespace eisp::test
