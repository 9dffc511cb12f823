// The frame every chart shares: plot area, title, axis labels, and the value-to-pixel maps of a
// linear or a log axis.
#pragma once

#include <cairo.h>

#include <string>
#include <vector>

namespace eisp::render {

struct PlotFrame {
  double left = 80, top = 56, width = 640, height = 360;  // the plot area, in pixels
  double y_lo = 0, y_hi = 1;
  bool y_log = false;

  double canvas_width() const { return left + width + 30; }
  double canvas_height() const { return top + height + 76; }
  double y_at(double v) const;  // pixel row of value v
};

// Title, axis lines, y ticks with grid lines and the axis titles.
void draw_plot_frame(cairo_t* cr, const PlotFrame& f, const std::string& title, const std::string& x_title,
                     const std::string& y_title);
// A label under the x axis at pixel column x.
void draw_x_label(cairo_t* cr, const PlotFrame& f, double x, const std::string& label);

}  // namespace eisp::render
