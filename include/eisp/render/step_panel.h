// One step of a mission drawn in the style of the paper's reward-evolution figure (Sec. V):
// rewards as a heat map, the sensing range, the planned path, the robot, targets and the goal;
// plus the colour bar and the key that the step pictures and the summary sheet share.
#pragma once

#include <cairo.h>

#include "eisp/render/colour_map.h"
#include "eisp/render/trace.h"

namespace eisp::render {

struct PanelStyle {
  double cell = 72;            // side of a grid cell, in pixels
  bool show_values = true;     // the reward printed in each cell
  bool show_knowledge = true;  // the robot's knowledge m(x) printed under it
};

struct Size {
  double width = 0;
  double height = 0;
};

// A cell size that keeps a panel near 600 px wide, with text only where it stays legible.
PanelStyle panel_style_for(const Trace& trace, double target_grid_px = 600);
// One colour scale for all steps of the mission, so that the pictures can be compared.
RewardColourScale mission_colour_scale(const Trace& trace);

Size step_panel_size(const Trace& trace, const PanelStyle& style);
// Offset of the grid's top-left corner inside a panel (title and axis numbers come first).
Size panel_grid_offset();
// Draws step `step_index` (title, axes and grid) with its top-left corner at (x, y).
void draw_step_panel(cairo_t* cr, const Trace& trace, int step_index, const RewardColourScale& scale, double x,
                     double y, const PanelStyle& style);

Size colour_bar_size(double grid_height);
void draw_colour_bar(cairo_t* cr, const RewardColourScale& scale, double x, double y, double grid_height);

Size legend_size(const Trace& trace);
void draw_legend(cairo_t* cr, const Trace& trace, double x, double y);

// "energy left 7 (motion 4, service 3)", or "energy left 7" for a pooled policy: the numbers the
// step's pictures and the replay page print.
std::string energy_text(const TraceStep& step);

// Short mark of a target type in its diamond: the first letter, or more when two types share it.
std::string target_mark(const Trace& trace, const std::string& symbol);

}  // namespace eisp::render
