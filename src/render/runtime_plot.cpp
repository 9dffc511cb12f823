// Planning time against grid size on a log axis, one line per backend (see plots.h).
#include <algorithm>
#include <cmath>
#include <limits>

#include "eisp/input_error.h"
#include "eisp/render/canvas.h"
#include "eisp/render/plots.h"
#include "plot_frame.h"

namespace eisp::render {
namespace {

// Tableau-like palette: distinct in colour and in grey.
const Rgb kSeries[] = {{0.12, 0.47, 0.71}, {0.85, 0.37, 0.01}, {0.17, 0.63, 0.17},
                       {0.84, 0.15, 0.16}, {0.58, 0.4, 0.74},  {0.55, 0.34, 0.29}};

}  // namespace

void write_runtime_plot(const std::string& path, const std::vector<RuntimeSeries>& series, const std::string& title) {
  int n_lo = std::numeric_limits<int>::max(), n_hi = std::numeric_limits<int>::min();
  double s_lo = std::numeric_limits<double>::infinity(), s_hi = 0;
  for (const auto& s : series)
    for (const auto& [n, sec] : s.grid_size_to_seconds) {
      n_lo = std::min(n_lo, n);
      n_hi = std::max(n_hi, n);
      if (sec > 0) {
        s_lo = std::min(s_lo, sec);
        s_hi = std::max(s_hi, sec);
      }
    }
  if (s_hi <= 0) throw InputError("", "a runtime plot needs at least one positive time");
  PlotFrame f;
  f.y_log = true;
  f.y_lo = std::pow(10.0, std::floor(std::log10(s_lo)));
  f.y_hi = std::pow(10.0, std::ceil(std::log10(s_hi)));
  if (f.y_hi <= f.y_lo) f.y_hi = f.y_lo * 10;
  const double span = std::max(1, n_hi - n_lo);
  auto x_at = [&](int n) { return f.left + 30 + (f.width - 60) * (n - n_lo) / span; };

  Canvas canvas(image_format_of(path), f.canvas_width(), f.canvas_height());
  cairo_t* cr = canvas.cr();
  draw_plot_frame(cr, f, title, "grid size n (n x n cells)", "runtime (log scale)");
  for (int n = n_lo; n <= n_hi; ++n) draw_x_label(cr, f, x_at(n), std::to_string(n) + "x" + std::to_string(n));
  double legend_y = f.top + 12;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const Rgb colour = kSeries[i % std::size(kSeries)];
    auto points = series[i].grid_size_to_seconds;
    std::sort(points.begin(), points.end());
    // Times of zero cannot sit on a log axis; they are dropped, not clamped to a fake value.
    std::erase_if(points, [](const auto& p) { return !(p.second > 0); });
    set_colour(cr, colour);
    cairo_set_line_width(cr, 2);
    for (std::size_t k = 0; k < points.size(); ++k) {
      const double x = x_at(points[k].first), y = f.y_at(points[k].second);
      if (k == 0)
        cairo_move_to(cr, x, y);
      else
        cairo_line_to(cr, x, y);
    }
    cairo_stroke(cr);
    for (const auto& [n, sec] : points) {
      cairo_arc(cr, x_at(n), f.y_at(sec), 4, 0, 2 * M_PI);
      cairo_fill(cr);
    }
    cairo_rectangle(cr, f.left + 14, legend_y - 5, 22, 10);
    cairo_fill(cr);
    draw_text(cr, f.left + 42, legend_y, series[i].backend, {12, false, {0.1, 0.1, 0.1}, Align::start, Align::centre});
    legend_y += 18;
  }
  canvas.save(path);
}

}  // namespace eisp::render
