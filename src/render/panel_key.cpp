// The colour bar and the key beside the step panels, so a picture reads without a legend lookup.
#include <cmath>
#include <vector>

#include "eisp/render/canvas.h"
#include "eisp/render/nice_ticks.h"
#include "eisp/render/reward_format.h"
#include "eisp/render/step_panel.h"
#include "marks.h"

namespace eisp::render {
namespace {

constexpr double kBarWidth = 22;
constexpr double kRow = 24;  // height of one key entry
constexpr double kKeyWidth = 290;

}  // namespace

Size colour_bar_size(double grid_height) {
  return {kBarWidth + 86, grid_height};
}

void draw_colour_bar(cairo_t* cr, const RewardColourScale& scale, double x, double y, double height) {
  const double vmin = scale.vmin(), vmax = scale.vmax();
  auto at = [&](double v) { return y + (vmax - v) / (vmax - vmin) * height; };
  cairo_pattern_t* gradient = cairo_pattern_create_linear(0, y, 0, y + height);
  const double zero = (vmax - 0) / (vmax - vmin);
  const auto& stops = RewardColourScale::positive_stops();
  for (auto it = stops.rbegin(); it != stops.rend(); ++it)
    cairo_pattern_add_color_stop_rgb(gradient, zero * (1 - it->at), it->colour.r, it->colour.g, it->colour.b);
  const Rgb n0 = RewardColourScale::negative_near_zero(), n1 = RewardColourScale::negative_at_min();
  cairo_pattern_add_color_stop_rgb(gradient, zero, n0.r, n0.g, n0.b);
  cairo_pattern_add_color_stop_rgb(gradient, 1, n1.r, n1.g, n1.b);
  cairo_rectangle(cr, x, y, kBarWidth, height);
  cairo_set_source(cr, gradient);
  cairo_fill_preserve(cr);
  cairo_pattern_destroy(gradient);
  set_colour(cr, {0.3, 0.3, 0.3});
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);

  draw_text(cr, x, y - 8, "reward R(x)", {12, true, {0.1, 0.1, 0.1}, Align::start, Align::end});
  const TextStyle label{11, false, {0.15, 0.15, 0.15}, Align::start, Align::centre};
  auto tick = [&](double v, const std::string& text) {
    cairo_move_to(cr, x + kBarWidth, at(v));
    cairo_line_to(cr, x + kBarWidth + 5, at(v));
    set_colour(cr, {0.3, 0.3, 0.3});
    cairo_stroke(cr);
    draw_text(cr, x + kBarWidth + 8, at(v), text, label);
  };
  // A round tick too close to the vmin tick would print over it.
  for (double v : nice_ticks(0, vmax, 5))
    if (at(vmin) - at(v) >= 14) tick(v, format_reward(v));
  tick(vmin, vmin == -1 ? "-1 visited" : format_reward(vmin));
}

Size legend_size(const Trace& trace) {
  return {kKeyWidth, kRow * (12 + static_cast<double>(trace.targets.size()))};
}

void draw_legend(cairo_t* cr, const Trace& trace, double x, double y) {
  const TextStyle text{12, false, {0.12, 0.12, 0.12}, Align::start, Align::centre};
  const double icon = 18, tx = x + icon + 10;
  double row = y + kRow / 2;
  draw_text(cr, x, row, "key", {13, true, {0.1, 0.1, 0.1}, Align::start, Align::centre});
  auto entry = [&](const std::string& label, auto&& draw_icon) {
    row += kRow;
    draw_icon(x + icon / 2, row);
    draw_text(cr, tx, row, label, text);
  };
  entry("robot", [&](double cx, double cy) { marks::robot(cr, cx, cy, icon * 0.4); });
  entry("planned path to the goal", [&](double cx, double cy) {
    marks::arrow(cr, cx - icon * 0.6, cy, cx + icon * 0.3, cy, 1.6, 6);
    marks::path_node(cr, cx + icon * 0.55, cy, 3.5);
  });
  entry("in sensing range (distance \u2264 D = " + std::to_string(trace.D) + ")", [&](double cx, double cy) {
    marks::inset_outline(cr, cx - icon / 2, cy - icon / 2, icon, icon, 3, marks::kSensing);
  });
  const std::string example = trace.targets.empty() ? "T" : target_mark(trace, trace.targets.begin()->first);
  entry("target, hidden (not yet identified)", [&](double cx, double cy) {
    marks::target_diamond(cr, cx, cy, icon * 0.5, marks::TargetState::hidden, example);
  });
  entry("target, identified by the robot", [&](double cx, double cy) {
    marks::target_diamond(cr, cx, cy, icon * 0.5, marks::TargetState::identified, example);
  });
  entry("target, serviced", [&](double cx, double cy) {
    marks::target_diamond(cr, cx, cy, icon * 0.5, marks::TargetState::serviced, example);
  });
  entry("goal cell", [&](double cx, double cy) {
    marks::inset_outline(cr, cx - icon / 2, cy - icon / 2, icon, icon, 2.5, marks::kGoal, true);
  });
  entry("blocked cell",
        [&](double cx, double cy) { marks::blocked_cell(cr, cx - icon / 2, cy - icon / 2, icon, icon); });
  entry("visited cell (reward -1)", [&](double cx, double cy) {
    cairo_rectangle(cr, cx - icon / 2, cy - icon / 2, icon, icon);
    set_colour(cr, RewardColourScale::negative_at_min());
    cairo_fill(cr);
  });
  row += kRow;
  draw_text(cr, x, row, "in a cell: reward R(x) on top,", text);
  row += kRow * 0.75;
  draw_text(cr, x, row, "the robot's knowledge m(x) below (? = unseen)", text);
  row += kRow;
  for (const auto& [name, t] : trace.targets) {
    entry(name + ": reward " + format_reward(t.reward) + ", service energy " + std::to_string(t.service_energy),
          [&](double cx, double cy) {
            marks::target_diamond(cr, cx, cy, icon * 0.5, marks::TargetState::identified, target_mark(trace, name));
          });
  }
}

}  // namespace eisp::render
