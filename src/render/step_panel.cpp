// Draws one mission step as a heat-map panel (see step_panel.h): paper Sec. V, Fig. "reward
// evolution", with a title giving t and the energies left.
#include "eisp/render/step_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "eisp/render/canvas.h"
#include "eisp/render/reward_format.h"
#include "eisp/utf8_text.h"
#include "marks.h"

namespace eisp::render {
namespace {

constexpr double kTitleHeight = 50;
constexpr double kAxisBand = 18;  // room for the row and column numbers

std::string pretty_symbol(const std::string& s) {
  std::string out = s;
  std::replace(out.begin(), out.end(), '_', ' ');
  return out;
}

std::string step_title(const Trace& trace, int k) {
  const TraceStep& s = trace.steps[k];
  std::string title = "t = " + std::to_string(s.t);
  if (s.cell == trace.goal && !s.plan) title += "   goal reached";
  if (s.serviced)
    title += "   serviced " + pretty_symbol(s.serviced->symbol) + " (+" + format_reward(s.serviced->reward) + ")";
  return title;
}

marks::TargetState target_state(const Trace& trace, int k, GridCell c) {
  const int serviced = trace.service_step(c);
  if (serviced >= 0 && serviced <= k) return marks::TargetState::serviced;
  const auto& m = trace.steps[k].knowledge[trace.index(c)];
  return m && m->level == 0 ? marks::TargetState::identified : marks::TargetState::hidden;
}

struct GridGeometry {
  double x0, y0, cell;
  double left(int col) const { return x0 + col * cell; }
  double top(int row) const { return y0 + row * cell; }
  // Path nodes and the robot sit a little below the centre, leaving the top of a cell to the
  // reward value and the START/GOAL and target marks.
  double cx(GridCell c) const { return left(c.col) + cell / 2; }
  double cy(GridCell c) const { return top(c.row) + cell * 0.6; }
};

void draw_cell(cairo_t* cr, const Trace& trace, int k, const RewardColourScale& scale, const GridGeometry& g,
               GridCell c, const PanelStyle& style) {
  const double x = g.left(c.col), y = g.top(c.row), s = g.cell;
  if (trace.blocked(c)) {
    marks::blocked_cell(cr, x, y, s, s);
    if (style.show_knowledge)
      draw_text(
          cr, x + s / 2, y + s / 2, "blocked",
          {fitting_size(cr, "blocked", s - 8, s * 0.16), false, {0.92, 0.92, 0.92}, Align::centre, Align::centre});
    return;
  }
  const TraceStep& step = trace.steps[k];
  const auto& rewards = step.rewards;
  // The goal step has no rewards; its cells show where the robot went (the visited colour).
  bool visited = false;
  for (int j = 0; j <= k && !visited; ++j) visited = trace.steps[j].cell == c;
  const Rgb fill = rewards   ? scale.colour((*rewards)[trace.index(c)])
                   : visited ? RewardColourScale::negative_at_min()
                             : marks::kNoReward;
  cairo_rectangle(cr, x, y, s, s);
  set_colour(cr, fill);
  cairo_fill(cr);
  const Rgb ink = text_colour_on(fill);
  if (style.show_values && rewards) {
    const std::string v = format_reward((*rewards)[trace.index(c)]);
    draw_text(cr, x + s / 2, y + s * 0.36, v,
              {fitting_size(cr, v, s * 0.62, s * 0.2, true), true, ink, Align::centre, Align::centre});
  }
  if (style.show_knowledge) {
    const auto& m = step.knowledge[trace.index(c)];
    const std::string text = m && m->symbol ? pretty_symbol(*m->symbol) : "?";
    draw_text(cr, x + s / 2, y + s * 0.87, text,
              {fitting_size(cr, text, s - 6, s * 0.15), false, ink, Align::centre, Align::centre});
  }
}

void draw_corner_labels(cairo_t* cr, const Trace& trace, const GridGeometry& g) {
  const double s = g.cell;
  auto label = [&](GridCell c, const std::string& text, Rgb colour) {
    const double size = fitting_size(cr, text, s * 0.5, s * 0.13, true);
    const double w = text_width(cr, text, size, true);
    const double x = g.left(c.col) + 2, y = g.top(c.row) + 2;
    cairo_rectangle(cr, x, y, w + 4, size * 1.25);
    set_colour(cr, {1, 1, 1}, 0.85);
    cairo_fill(cr);
    draw_text(cr, x + 2, y + size * 0.62, text, {size, true, colour, Align::start, Align::centre});
  };
  if (!(trace.start == trace.goal)) label(trace.start, "START", {0.15, 0.15, 0.15});
  label(trace.goal, "GOAL", marks::kGoal);
}

void draw_plan(cairo_t* cr, const std::vector<GridCell>& plan, const GridGeometry& g) {
  const double s = g.cell;
  for (std::size_t k = 1; k < plan.size(); ++k) {
    const double x0 = g.cx(plan[k - 1]), y0 = g.cy(plan[k - 1]);
    const double x1 = g.cx(plan[k]), y1 = g.cy(plan[k]);
    const double len = std::hypot(x1 - x0, y1 - y0);
    if (len <= 0) continue;
    // Shorten both ends so arrows run between the nodes, not over them.
    const double cut0 = (k == 1 ? 0.2 : 0.09) * s, cut1 = 0.09 * s;
    const double ux = (x1 - x0) / len, uy = (y1 - y0) / len;
    marks::arrow(cr, x0 + ux * cut0, y0 + uy * cut0, x1 - ux * cut1, y1 - uy * cut1, std::max(1.2, s * 0.03),
                 std::max(5.0, s * 0.13));
  }
  for (std::size_t k = 1; k < plan.size(); ++k)
    marks::path_node(cr, g.cx(plan[k]), g.cy(plan[k]), std::max(2.5, s * 0.065));
}

}  // namespace

PanelStyle panel_style_for(const Trace& trace, double target_grid_px) {
  PanelStyle style;
  const int n = std::max(trace.rows, trace.cols);
  style.cell = std::clamp(target_grid_px / n, 16.0, 72.0);
  style.show_values = style.cell >= 34;
  style.show_knowledge = style.cell >= 56;
  return style;
}

RewardColourScale mission_colour_scale(const Trace& trace) {
  std::vector<double> all;
  for (const auto& s : trace.steps)
    if (s.rewards) all.insert(all.end(), s.rewards->begin(), s.rewards->end());
  // The best target reward is included so that a known target always reads as the top colour.
  for (const auto& [name, t] : trace.targets) all.push_back(t.reward);
  return RewardColourScale::for_rewards(all);
}

Size panel_grid_offset() {
  return {kAxisBand, kTitleHeight + kAxisBand};
}

Size step_panel_size(const Trace& trace, const PanelStyle& style) {
  return {kAxisBand + trace.cols * style.cell, kTitleHeight + kAxisBand + trace.rows * style.cell};
}

void draw_step_panel(cairo_t* cr, const Trace& trace, int k, const RewardColourScale& scale, double x, double y,
                     const PanelStyle& style) {
  const TraceStep& step = trace.steps[k];
  const Size size = step_panel_size(trace, style);
  const double title_size = std::min(17.0, size.width / 18);
  draw_text(cr, x + kAxisBand, y + 4, step_title(trace, k),
            {title_size, true, {0.1, 0.1, 0.1}, Align::start, Align::start});
  draw_text(cr, x + kAxisBand, y + 8 + title_size * 1.3, energy_text(step),
            {title_size * 0.8, false, {0.25, 0.25, 0.25}, Align::start, Align::start});

  const GridGeometry g{x + kAxisBand, y + kTitleHeight + kAxisBand, style.cell};
  const TextStyle axis{std::min(11.0, style.cell * 0.4), false, {0.4, 0.4, 0.4}, Align::centre, Align::centre};
  for (int c = 0; c < trace.cols; ++c)
    draw_text(cr, g.left(c) + g.cell / 2, g.y0 - kAxisBand / 2, std::to_string(c), axis);
  for (int r = 0; r < trace.rows; ++r)
    draw_text(cr, g.x0 - kAxisBand / 2, g.top(r) + g.cell / 2, std::to_string(r), axis);

  for (int r = 0; r < trace.rows; ++r)
    for (int c = 0; c < trace.cols; ++c) draw_cell(cr, trace, k, scale, g, {r, c}, style);

  // Thin white lines separate the cells, as in a heat map; a dark frame bounds the grid.
  cairo_save(cr);
  set_colour(cr, {1, 1, 1});
  cairo_set_line_width(cr, 1);
  for (int r = 1; r < trace.rows; ++r) {
    cairo_move_to(cr, g.x0, g.top(r));
    cairo_line_to(cr, g.x0 + trace.cols * g.cell, g.top(r));
  }
  for (int c = 1; c < trace.cols; ++c) {
    cairo_move_to(cr, g.left(c), g.y0);
    cairo_line_to(cr, g.left(c), g.y0 + trace.rows * g.cell);
  }
  cairo_stroke(cr);
  cairo_rectangle(cr, g.x0, g.y0, trace.cols * g.cell, trace.rows * g.cell);
  set_colour(cr, {0.3, 0.3, 0.3});
  cairo_stroke(cr);
  cairo_restore(cr);

  const double outline = std::max(2.0, g.cell * 0.05);
  marks::inset_outline(cr, g.left(trace.goal.col), g.top(trace.goal.row), g.cell, g.cell, outline, marks::kGoal, true);
  for (int r = 0; r < trace.rows; ++r)
    for (int c = 0; c < trace.cols; ++c)
      if (!trace.blocked({r, c}) && std::abs(r - step.cell.row) + std::abs(c - step.cell.col) <= trace.D)
        marks::inset_outline(cr, g.left(c), g.top(r), g.cell, g.cell, outline, marks::kSensing);

  draw_corner_labels(cr, trace, g);
  for (int r = 0; r < trace.rows; ++r)
    for (int c = 0; c < trace.cols; ++c)
      if (auto target = trace.target_at({r, c}))
        marks::target_diamond(cr, g.left(c) + g.cell * 0.83, g.top(r) + g.cell * 0.16, g.cell * 0.13,
                              target_state(trace, k, {r, c}), target_mark(trace, *target));
  if (step.plan) draw_plan(cr, *step.plan, g);
  marks::robot(cr, g.cx(step.cell), g.cy(step.cell), g.cell * 0.13);
}

// The trace's own numbers (SPEC §5): the motion and service parts only for a split policy.
std::string energy_text(const TraceStep& s) {
  std::string text = "energy left " + std::to_string(s.energy_left);
  if (s.motion_energy_left && s.service_energy_left)
    text += " (motion " + std::to_string(*s.motion_energy_left) + ", service " +
            std::to_string(*s.service_energy_left) + ")";
  return text;
}

std::string target_mark(const Trace& trace, const std::string& symbol) {
  // Prefixes end on whole characters: a byte cut in the middle of one (an emoji's first byte)
  // would be invalid UTF-8 in the pictures and the page data.
  auto next = [&](std::size_t at) { return at + std::max<std::size_t>(1, utf8::decode_at(symbol, at).bytes); };
  for (std::size_t len = next(0); len < symbol.size(); len = next(len)) {
    bool unique = true;
    for (const auto& [other, t] : trace.targets)
      if (other != symbol && other.compare(0, len, symbol, 0, len) == 0) unique = false;
    if (unique) return symbol.substr(0, len);
  }
  return symbol;
}

}  // namespace eisp::render
