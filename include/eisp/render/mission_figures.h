// The pictures of `eisp render`: one figure per mission step and a summary sheet with chosen
// steps side by side, as PNG and/or SVG.
#pragma once

#include <string>
#include <vector>

#include "eisp/render/trace.h"

namespace eisp::render {

struct FigureOptions {
  bool png = true;
  bool svg = true;
  std::vector<int> summary_steps;  // values of t; empty: chosen by default_summary_steps
};

// Up to `max_panels` steps spread evenly from the first to the last (both included).
std::vector<int> default_summary_steps(int step_count, int max_panels = 6);

// Where things are in a step picture, in pixels (the same for every step of a trace).
struct FigureGeometry {
  double width = 0, height = 0;   // of the whole picture
  double grid_x = 0, grid_y = 0;  // top-left corner of cell [0, 0]
  double cell = 0;                // side of a cell
};
FigureGeometry step_figure_geometry(const Trace& trace);

// Writes the picture of step index k; the format follows the extension of path.
void write_step_figure(const Trace& trace, int k, const std::string& path);
// Writes the steps with the given t side by side, sharing one colour bar and key.
void write_summary_sheet(const Trace& trace, const std::vector<int>& steps, const std::string& path);
// Writes step_NNN.png/.svg for every step and summary.png/.svg into out_dir (created if
// missing); returns the paths written, in order.
std::vector<std::string> write_mission_figures(const Trace& trace, const std::string& out_dir,
                                               const FigureOptions& options);

}  // namespace eisp::render
