// Regret per case as bars (mean) with a +-1 std whisker and min/max ticks (see plots.h).
#include <algorithm>
#include <cmath>

#include "eisp/input_error.h"
#include "eisp/render/canvas.h"
#include "eisp/render/nice_ticks.h"
#include "eisp/render/plots.h"
#include "eisp/render/reward_format.h"
#include "plot_frame.h"

namespace eisp::render {

void write_regret_plot(const std::string& path, const std::vector<RegretBar>& bars, const std::string& title) {
  if (bars.empty()) throw InputError("", "a regret plot needs at least one case");
  PlotFrame f;
  f.width = std::max(420.0, 86.0 * static_cast<double>(bars.size()));
  double lo = 0, hi = 0;
  for (const auto& b : bars) {
    lo = std::min({lo, b.min, b.mean - b.std});
    hi = std::max({hi, b.max, b.mean + b.std});
  }
  if (hi <= lo) hi = lo + 1;
  // Round the axis out to the next tick so the tallest whisker is not cut by the frame.
  const auto ticks = nice_ticks(lo, hi, 6);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
  f.y_lo = std::floor(lo / step) * step;
  f.y_hi = std::ceil(hi / step) * step;
  if (f.y_hi <= f.y_lo) f.y_hi = f.y_lo + step;

  Canvas canvas(image_format_of(path), f.canvas_width(), f.canvas_height());
  cairo_t* cr = canvas.cr();
  draw_plot_frame(cr, f, title, "case (grid, energy E, targets present)", "regret");
  const double slot = f.width / static_cast<double>(bars.size());
  const double bar_w = slot * 0.55;
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const RegretBar& b = bars[i];
    const double cx = f.left + slot * (static_cast<double>(i) + 0.5);
    const double y0 = f.y_at(0), y1 = f.y_at(b.mean);
    cairo_rectangle(cr, cx - bar_w / 2, std::min(y0, y1), bar_w, std::fabs(y1 - y0));
    set_colour(cr, {0.27, 0.51, 0.71});
    cairo_fill(cr);
    cairo_set_line_width(cr, 1.6);
    set_colour(cr, {0.1, 0.1, 0.1});
    const double ya = f.y_at(b.mean - b.std), yb = f.y_at(b.mean + b.std);
    cairo_move_to(cr, cx, ya);
    cairo_line_to(cr, cx, yb);
    for (double y : {ya, yb}) {
      cairo_move_to(cr, cx - bar_w * 0.22, y);
      cairo_line_to(cr, cx + bar_w * 0.22, y);
    }
    cairo_stroke(cr);
    set_colour(cr, {0.85, 0.33, 0.1});
    cairo_set_line_width(cr, 2.2);
    for (double v : {b.min, b.max}) {
      cairo_move_to(cr, cx + bar_w * 0.3, f.y_at(v));
      cairo_line_to(cr, cx + bar_w * 0.55, f.y_at(v));
    }
    cairo_stroke(cr);
    draw_text(cr, cx, y1 - 10, format_reward(b.mean), {10, false, {0.1, 0.1, 0.1}, Align::centre, Align::centre});
    draw_x_label(cr, f, cx, b.label);
  }
  draw_text(cr, f.left + f.width, 40,
            "bar: mean   black whisker: \u00b11 std   orange ticks: min and max over scenarios",
            {11, false, {0.25, 0.25, 0.25}, Align::end, Align::centre});
  canvas.save(path);
}

}  // namespace eisp::render
