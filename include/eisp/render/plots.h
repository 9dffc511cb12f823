// Charts of results for `eisp evaluate --plot` and `eisp bench --plot`: regret per case as one
// bar per policy with its spread and the paper's regret marked, and planning time against grid
// size on a log axis, one line per backend.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace eisp::render {

// One case of the regret table (paper Table I) over its scenarios.
struct RegretBar {
  std::string label;  // e.g. "4x4 E15 T3"
  double mean = 0;
  double std = 0;  // drawn as a whisker of +-1 std around the mean
  double min = 0;  // min and max drawn as small ticks
  double max = 0;
};

// One case: a bar per policy (in the order of the plot's policies) and the paper's regret.
struct RegretCase {
  std::string label;            // e.g. "4x4 E15 T3"
  std::vector<RegretBar> bars;  // labels unused
  std::optional<double> paper;
};

// One backend's runtimes (paper Table II): grid side n of an n x n grid -> seconds.
struct RuntimeSeries {
  std::string backend;
  std::vector<std::pair<int, double>> grid_size_to_seconds;
};

// The format follows the extension (.png or .svg); throws eisp::InputError on another
// extension or empty data, std::runtime_error when the file cannot be written.
void write_regret_plot(const std::string& path, const std::vector<RegretBar>& bars,
                       const std::string& title = "Regret per case (F.I. - EISP service reward)");
// Grouped bars: per case one bar per policy, a legend of `policies`, the paper's regret as a
// dashed mark across the case.
void write_regret_plot(const std::string& path, const std::vector<std::string>& policies,
                       const std::vector<RegretCase>& cases,
                       const std::string& title = "Regret per case and policy (F.I. - policy service reward)");
void write_runtime_plot(const std::string& path, const std::vector<RuntimeSeries>& series,
                        const std::string& title = "First planning step: runtime against grid size");

}  // namespace eisp::render
