// Input errors: bad scenario or option values, reported with the JSON path of the field at fault.
// This is a different channel from a planner's status (SPEC, STYLE "two kinds of status").
#pragma once

#include <stdexcept>
#include <string>

namespace eisp {

class InputError : public std::runtime_error {
 public:
  // path: dotted JSON path such as "refinement.levels.1.Sedimentary" (may be empty).
  InputError(std::string path, const std::string& problem)
      : std::runtime_error(path.empty() ? problem : path + ": " + problem), path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace eisp
