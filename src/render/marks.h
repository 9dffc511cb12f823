// The marks drawn on the grid (target diamonds, arrows, the robot, hatching, outlines), shared
// by the step panel and its key so that the key shows exactly what the grid shows.
#pragma once

#include <cairo.h>

#include <string>

#include "eisp/render/colour_map.h"

namespace eisp::render::marks {

// Colours of the paper's figure: cyan sensing range, dark blue path nodes, purple targets.
inline constexpr Rgb kSensing{0.0, 0.78, 0.9};
inline constexpr Rgb kPathNode{0.05, 0.18, 0.55};
inline constexpr Rgb kArrow{0.05, 0.05, 0.05};
inline constexpr Rgb kTarget{0.5, 0.15, 0.65};
inline constexpr Rgb kGoal{0.0, 0.45, 0.2};
inline constexpr Rgb kBlocked{0.33, 0.33, 0.35};
inline constexpr Rgb kRobot{0.08, 0.08, 0.1};
inline constexpr Rgb kNoReward{0.93, 0.93, 0.93};

enum class TargetState { hidden, identified, serviced };

// A diamond of half-diagonal `half` centred at (cx, cy) with `mark` (a letter) inside.
void target_diamond(cairo_t* cr, double cx, double cy, double half, TargetState state, const std::string& mark);
void arrow(cairo_t* cr, double x0, double y0, double x1, double y1, double width, double head);
void path_node(cairo_t* cr, double cx, double cy, double radius);
void robot(cairo_t* cr, double cx, double cy, double radius);
void blocked_cell(cairo_t* cr, double x, double y, double w, double h);
void inset_outline(cairo_t* cr, double x, double y, double w, double h, double width, Rgb colour, bool dashed = false);

}  // namespace eisp::render::marks
