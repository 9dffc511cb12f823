// What `eisp evaluate` and `eisp merge` both do with a finished evaluation: print the table,
// write DIR/results.{json,csv} and DIR/table.md, draw the regret plot.
#pragma once

#include <string>

#include "eisp/evaluation/evaluation.h"

namespace eisp::cli {

// out and plot may be empty (nothing written).
void report_evaluation(const Evaluation& evaluation, const std::string& out, const std::string& plot);

}  // namespace eisp::cli
