// Chart frame and axes (see plot_frame.h).
#include "plot_frame.h"

#include <cmath>
#include <cstdio>

#include "eisp/render/canvas.h"
#include "eisp/render/nice_ticks.h"
#include "eisp/render/reward_format.h"

namespace eisp::render {
namespace {

std::string log_label(double v) {
  char buf[32];
  if (v >= 1) {
    std::snprintf(buf, sizeof buf, "%g s", v);
  } else if (v >= 1e-3) {
    std::snprintf(buf, sizeof buf, "%g ms", v * 1e3);
  } else {
    std::snprintf(buf, sizeof buf, "%g \u00b5s", v * 1e6);
  }
  return buf;
}

}  // namespace

double PlotFrame::y_at(double v) const {
  const double t =
      y_log ? (std::log10(v) - std::log10(y_lo)) / (std::log10(y_hi) - std::log10(y_lo)) : (v - y_lo) / (y_hi - y_lo);
  return top + height * (1 - t);
}

void draw_plot_frame(cairo_t* cr, const PlotFrame& f, const std::string& title, const std::string& x_title,
                     const std::string& y_title) {
  draw_text(cr, f.left, 18, title, {16, true, {0.1, 0.1, 0.1}, Align::start, Align::start});
  const std::vector<double> ticks = f.y_log ? decade_ticks(f.y_lo, f.y_hi) : nice_ticks(f.y_lo, f.y_hi, 6);
  const TextStyle label{11, false, {0.2, 0.2, 0.2}, Align::end, Align::centre};
  cairo_save(cr);
  cairo_set_line_width(cr, 1);
  for (double v : ticks) {
    if (v < f.y_lo * (1 - 1e-9) || v > f.y_hi * (1 + 1e-9)) continue;
    const double y = std::round(f.y_at(v)) + 0.5;
    set_colour(cr, {0.88, 0.88, 0.88});
    cairo_move_to(cr, f.left, y);
    cairo_line_to(cr, f.left + f.width, y);
    cairo_stroke(cr);
    draw_text(cr, f.left - 6, y, f.y_log ? log_label(v) : format_reward(v), label);
  }
  set_colour(cr, {0.25, 0.25, 0.25});
  cairo_move_to(cr, f.left, f.top);
  cairo_line_to(cr, f.left, f.top + f.height);
  cairo_line_to(cr, f.left + f.width, f.top + f.height);
  cairo_stroke(cr);
  cairo_restore(cr);
  draw_text(cr, f.left + f.width / 2, f.top + f.height + 52, x_title,
            {12, true, {0.15, 0.15, 0.15}, Align::centre, Align::centre});
  cairo_save(cr);
  cairo_translate(cr, 18, f.top + f.height / 2);
  cairo_rotate(cr, -M_PI / 2);
  draw_text(cr, 0, 0, y_title, {12, true, {0.15, 0.15, 0.15}, Align::centre, Align::centre});
  cairo_restore(cr);
}

void draw_x_label(cairo_t* cr, const PlotFrame& f, double x, const std::string& label) {
  draw_text(cr, x, f.top + f.height + 16, label,
            {fitting_size(cr, label, 120, 11), false, {0.2, 0.2, 0.2}, Align::centre, Align::centre});
}

}  // namespace eisp::render
