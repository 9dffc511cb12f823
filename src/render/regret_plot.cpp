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

namespace {

// The policies' bar colours (colour-blind-safe, as the runtime plot's lines).
Rgb policy_colour(std::size_t i) {
  static const Rgb colours[] = {{0.27, 0.51, 0.71}, {0.85, 0.37, 0.01}, {0.17, 0.63, 0.17},
                                {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}};
  return colours[i % (sizeof colours / sizeof colours[0])];
}

}  // namespace

void write_regret_plot(const std::string& path, const std::vector<RegretBar>& bars, const std::string& title) {
  std::vector<RegretCase> cases;
  for (const auto& b : bars) cases.push_back({b.label, {b}, std::nullopt});
  write_regret_plot(path, {"EISP"}, cases, title);
}

void write_regret_plot(const std::string& path, const std::vector<std::string>& policies,
                       const std::vector<RegretCase>& cases, const std::string& title) {
  if (cases.empty() || policies.empty()) throw InputError("", "a regret plot needs at least one case and policy");
  const std::size_t k = policies.size();
  PlotFrame f;
  f.width = std::max(420.0, (40.0 + 46.0 * static_cast<double>(k)) * static_cast<double>(cases.size()));
  double lo = 0, hi = 0;
  for (const auto& c : cases) {
    for (const auto& b : c.bars) {
      lo = std::min({lo, b.min, b.mean - b.std});
      hi = std::max({hi, b.max, b.mean + b.std});
    }
    if (c.paper) hi = std::max(hi, *c.paper);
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
  const double slot = f.width / static_cast<double>(cases.size());
  const double group_w = slot * 0.8, bar_w = group_w / static_cast<double>(k);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const RegretCase& c = cases[i];
    const double cx = f.left + slot * (static_cast<double>(i) + 0.5);
    for (std::size_t p = 0; p < c.bars.size() && p < k; ++p) {
      const RegretBar& b = c.bars[p];
      const double bx = cx - group_w / 2 + bar_w * (static_cast<double>(p) + 0.5);
      const double y0 = f.y_at(0), y1 = f.y_at(b.mean);
      cairo_rectangle(cr, bx - bar_w * 0.42, std::min(y0, y1), bar_w * 0.84, std::fabs(y1 - y0));
      set_colour(cr, policy_colour(p));
      cairo_fill(cr);
      cairo_set_line_width(cr, 1.4);
      set_colour(cr, {0.1, 0.1, 0.1});
      const double ya = f.y_at(b.mean - b.std), yb = f.y_at(b.mean + b.std);
      cairo_move_to(cr, bx, ya);
      cairo_line_to(cr, bx, yb);
      for (double y : {ya, yb}) {
        cairo_move_to(cr, bx - bar_w * 0.18, y);
        cairo_line_to(cr, bx + bar_w * 0.18, y);
      }
      cairo_stroke(cr);
      draw_text(cr, bx, std::min(y1, yb) - 9, format_reward(b.mean),
                {9, false, {0.1, 0.1, 0.1}, Align::centre, Align::centre});
    }
    if (c.paper) {
      const double y = f.y_at(*c.paper);
      const double dashes[] = {5.0, 3.0};
      cairo_set_dash(cr, dashes, 2, 0);
      cairo_set_line_width(cr, 2.0);
      set_colour(cr, {0.8, 0.0, 0.0});
      cairo_move_to(cr, cx - slot * 0.46, y);
      cairo_line_to(cr, cx + slot * 0.46, y);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    draw_x_label(cr, f, cx, c.label);
  }
  // Legend: a swatch per policy, and the paper's mark.
  double x = f.left;
  for (std::size_t p = 0; p < k; ++p) {
    cairo_rectangle(cr, x, 34, 12, 12);
    set_colour(cr, policy_colour(p));
    cairo_fill(cr);
    draw_text(cr, x + 16, 40, policies[p], {11, false, {0.2, 0.2, 0.2}, Align::start, Align::centre});
    x += 26 + 7.0 * static_cast<double>(policies[p].size());
  }
  draw_text(cr, f.left + f.width, 40, "whisker: \u00b11 std   red dashes: the paper's EISP regret",
            {11, false, {0.25, 0.25, 0.25}, Align::end, Align::centre});
  canvas.save(path);
}

}  // namespace eisp::render
