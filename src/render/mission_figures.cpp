// Composes step panels, the colour bar and the key into the files of `eisp render`
// (see mission_figures.h).
#include "eisp/render/mission_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "eisp/input_error.h"
#include "eisp/render/canvas.h"
#include "eisp/render/step_panel.h"

namespace eisp::render {
namespace {

constexpr double kMargin = 24;
constexpr double kGap = 34;         // between a grid and the colour bar, and between panels
constexpr double kSheetTitle = 40;  // the summary sheet's heading
constexpr double kBarTop = 68;      // colour bar starts level with the grid (title + axis band)

int step_index_of(const Trace& trace, int t) {
  for (std::size_t k = 0; k < trace.steps.size(); ++k)
    if (trace.steps[k].t == t) return static_cast<int>(k);
  throw InputError("steps", "the trace has no step t = " + std::to_string(t));
}

// Colour bar then key to the right of x; returns the width they take.
double draw_side(cairo_t* cr, const Trace& trace, const RewardColourScale& scale, double x, double y,
                 double grid_height) {
  draw_colour_bar(cr, scale, x, y, grid_height);
  const double bar = colour_bar_size(grid_height).width;
  draw_legend(cr, trace, x + bar + kGap / 2, y - 18);
  return bar + kGap / 2 + legend_size(trace).width;
}

}  // namespace

std::vector<int> default_summary_steps(int step_count, int max_panels) {
  std::vector<int> steps;
  const int n = std::min(step_count, max_panels);
  for (int i = 0; i < n; ++i) {
    const int t = n == 1 ? 0 : static_cast<int>(std::lround(i * (step_count - 1.0) / (n - 1)));
    if (steps.empty() || steps.back() != t) steps.push_back(t);
  }
  return steps;
}

FigureGeometry step_figure_geometry(const Trace& trace) {
  const PanelStyle style = panel_style_for(trace);
  const Size panel = step_panel_size(trace, style);
  const double grid_h = trace.rows * style.cell;
  const Size key = legend_size(trace);
  FigureGeometry g;
  g.width = std::ceil(kMargin + panel.width + kGap + colour_bar_size(grid_h).width + kGap / 2 + key.width + kMargin);
  g.height = std::ceil(kMargin + std::max(panel.height, kBarTop - 18 + key.height) + kMargin);
  g.grid_x = kMargin + panel_grid_offset().width;
  g.grid_y = kMargin + panel_grid_offset().height;
  g.cell = style.cell;
  return g;
}

void write_step_figure(const Trace& trace, int k, const std::string& path) {
  const PanelStyle style = panel_style_for(trace);
  const RewardColourScale scale = mission_colour_scale(trace);
  const FigureGeometry g = step_figure_geometry(trace);
  Canvas canvas(image_format_of(path), g.width, g.height);
  draw_step_panel(canvas.cr(), trace, k, scale, kMargin, kMargin, style);
  draw_side(canvas.cr(), trace, scale, kMargin + step_panel_size(trace, style).width + kGap, kMargin + kBarTop,
            trace.rows * style.cell);
  canvas.save(path);
}

void write_summary_sheet(const Trace& trace, const std::vector<int>& steps, const std::string& path) {
  if (steps.empty()) throw InputError("steps", "the summary sheet needs at least one step");
  std::vector<int> indices;
  for (int t : steps) indices.push_back(step_index_of(trace, t));
  // One row for up to four panels, else two rows, as the paper's figure lays them out.
  const int n = static_cast<int>(indices.size());
  const int per_row = n <= 4 ? n : (n + 1) / 2;
  const int rows = (n + per_row - 1) / per_row;
  const PanelStyle style = panel_style_for(trace, n <= 2 ? 480 : 380);
  const RewardColourScale scale = mission_colour_scale(trace);
  const Size panel = step_panel_size(trace, style);
  const double grid_h = trace.rows * style.cell;
  const Size key = legend_size(trace);
  const double panels_w = per_row * panel.width + (per_row - 1) * kGap;
  const double side_w = colour_bar_size(grid_h).width + kGap / 2 + key.width;
  const double panels_h = rows * panel.height + (rows - 1) * kGap;
  const double width = kMargin + panels_w + kGap + side_w + kMargin;
  const double height = kMargin + kSheetTitle + std::max(panels_h, kBarTop - 18 + key.height) + kMargin;
  Canvas canvas(image_format_of(path), width, height);
  cairo_t* cr = canvas.cr();
  const std::string heading = "Reward evolution over the mission: " + std::to_string(trace.rows) + "x" +
                              std::to_string(trace.cols) + " grid, " + std::to_string(trace.steps.size()) +
                              " arrivals, " + std::to_string(n) + " shown" +
                              (trace.policy ? ", policy " + *trace.policy : std::string());
  draw_text(cr, kMargin, kMargin, heading, {18, true, {0.1, 0.1, 0.1}, Align::start, Align::start});
  for (int i = 0; i < n; ++i) {
    const double x = kMargin + (i % per_row) * (panel.width + kGap);
    const double y = kMargin + kSheetTitle + (i / per_row) * (panel.height + kGap);
    draw_step_panel(cr, trace, indices[i], scale, x, y, style);
  }
  draw_side(cr, trace, scale, kMargin + panels_w + kGap, kMargin + kSheetTitle + kBarTop, grid_h);
  canvas.save(path);
}

std::vector<std::string> write_mission_figures(const Trace& trace, const std::string& out_dir,
                                               const FigureOptions& options) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error("cannot create directory '" + out_dir + "': " + ec.message());
  std::vector<std::string> extensions;
  if (options.png) extensions.push_back(".png");
  if (options.svg) extensions.push_back(".svg");
  const std::vector<int> summary = options.summary_steps.empty()
                                       ? default_summary_steps(static_cast<int>(trace.steps.size()))
                                       : options.summary_steps;
  for (int t : summary) step_index_of(trace, t);  // reject a bad choice before drawing anything
  std::vector<std::string> written;
  const std::filesystem::path dir(out_dir);
  for (std::size_t k = 0; k < trace.steps.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "step_%03d", trace.steps[k].t);
    for (const auto& ext : extensions) {
      written.push_back((dir / (name + ext)).string());
      write_step_figure(trace, static_cast<int>(k), written.back());
    }
  }
  for (const auto& ext : extensions) {
    written.push_back((dir / ("summary" + ext)).string());
    write_summary_sheet(trace, summary, written.back());
  }
  return written;
}

}  // namespace eisp::render
