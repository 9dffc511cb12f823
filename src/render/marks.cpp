// Drawing of the grid marks (see marks.h).
#include "marks.h"

#include <cmath>

#include "eisp/render/canvas.h"

namespace eisp::render::marks {

void target_diamond(cairo_t* cr, double cx, double cy, double half, TargetState state, const std::string& mark) {
  cairo_save(cr);
  cairo_move_to(cr, cx, cy - half);
  cairo_line_to(cr, cx + half, cy);
  cairo_line_to(cr, cx, cy + half);
  cairo_line_to(cr, cx - half, cy);
  cairo_close_path(cr);
  if (state == TargetState::hidden) {
    // Hidden: a hollow, dashed diamond, the planner does not know it is there.
    set_colour(cr, {1, 1, 1}, 0.85);
    cairo_fill_preserve(cr);
    const double dash[] = {half * 0.35, half * 0.2};
    cairo_set_dash(cr, dash, 2, 0);
    set_colour(cr, kTarget);
    cairo_set_line_width(cr, std::max(1.0, half * 0.16));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  } else {
    set_colour(cr, kTarget);
    cairo_fill_preserve(cr);
    set_colour(cr, {1, 1, 1});
    cairo_set_line_width(cr, std::max(1.0, half * 0.12));
    cairo_stroke(cr);
  }
  const std::string text = state == TargetState::serviced ? "\u2713" : mark;
  const Rgb ink = state == TargetState::hidden ? kTarget : Rgb{1, 1, 1};
  draw_text(cr, cx, cy, text,
            {fitting_size(cr, text, half * 1.1, half * 0.95, true), true, ink, Align::centre, Align::centre});
  cairo_restore(cr);
}

void arrow(cairo_t* cr, double x0, double y0, double x1, double y1, double width, double head) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  if (len <= head) return;
  const double ux = (x1 - x0) / len, uy = (y1 - y0) / len;
  const double bx = x1 - ux * head, by = y1 - uy * head;
  cairo_save(cr);
  set_colour(cr, kArrow);
  cairo_set_line_width(cr, width);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, bx, by);
  cairo_stroke(cr);
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, bx - uy * head * 0.55, by + ux * head * 0.55);
  cairo_line_to(cr, bx + uy * head * 0.55, by - ux * head * 0.55);
  cairo_close_path(cr);
  cairo_fill(cr);
  cairo_restore(cr);
}

namespace {

// A filled disc with a white ring, the shape of path nodes and of the robot.
void ringed_disc(cairo_t* cr, double cx, double cy, double radius, Rgb fill, double ring_width) {
  cairo_arc(cr, cx, cy, radius, 0, 2 * M_PI);
  set_colour(cr, fill);
  cairo_fill_preserve(cr);
  set_colour(cr, {1, 1, 1});
  cairo_set_line_width(cr, ring_width);
  cairo_stroke(cr);
}

}  // namespace

void path_node(cairo_t* cr, double cx, double cy, double radius) {
  cairo_save(cr);
  ringed_disc(cr, cx, cy, radius, kPathNode, std::max(0.8, radius * 0.3));
  cairo_restore(cr);
}

void robot(cairo_t* cr, double cx, double cy, double radius) {
  cairo_save(cr);
  ringed_disc(cr, cx, cy, radius, kRobot, std::max(1.5, radius * 0.22));
  // An inner dot makes the robot read as a marker, not as a dark cell value.
  cairo_arc(cr, cx, cy, radius * 0.3, 0, 2 * M_PI);
  set_colour(cr, kSensing);
  cairo_fill(cr);
  cairo_restore(cr);
}

void blocked_cell(cairo_t* cr, double x, double y, double w, double h) {
  cairo_save(cr);
  cairo_rectangle(cr, x, y, w, h);
  set_colour(cr, kBlocked);
  cairo_fill_preserve(cr);
  cairo_clip(cr);
  set_colour(cr, {0.6, 0.6, 0.62});
  cairo_set_line_width(cr, std::max(1.0, w * 0.03));
  const double step = std::max(4.0, w / 6);
  for (double d = -h; d < w; d += step) {
    cairo_move_to(cr, x + d, y + h);
    cairo_line_to(cr, x + d + h, y);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

void inset_outline(cairo_t* cr, double x, double y, double w, double h, double width, Rgb colour, bool dashed) {
  cairo_save(cr);
  cairo_rectangle(cr, x + width / 2 + 1, y + width / 2 + 1, w - width - 2, h - width - 2);
  if (dashed) {
    const double dash[] = {width * 2, width * 1.2};
    cairo_set_dash(cr, dash, 2, 0);
  }
  set_colour(cr, colour);
  cairo_set_line_width(cr, width);
  cairo_stroke(cr);
  cairo_restore(cr);
}

}  // namespace eisp::render::marks
