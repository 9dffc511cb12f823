// Input errors: bad scenario or option values, reported with the JSON path of the field at fault.
// This is a different channel from a planner's status (SPEC, STYLE "two kinds of status").
#pragma once

#include <stdexcept>
#include <string>

#include "eisp/utf8_text.h"

namespace eisp {

class InputError : public std::runtime_error {
 public:
  // path: dotted JSON path such as "refinement.levels.1.Sedimentary" (may be empty). Both the
  // path and the problem may quote names from the input: they are kept escaped for the terminal
  // (utf8::escape_for_terminal), so what() never holds a control character or invalid UTF-8.
  InputError(const std::string& path, const std::string& problem)
      : std::runtime_error(message(utf8::escape_for_terminal(path), utf8::escape_for_terminal(problem))),
        path_(utf8::escape_for_terminal(path)) {}
  const std::string& path() const { return path_; }

 private:
  static std::string message(const std::string& path, const std::string& problem) {
    return path.empty() ? problem : path + ": " + problem;
  }
  std::string path_;
};

}  // namespace eisp
