// A Cairo drawing surface that becomes a PNG or an SVG file, chosen by the file's extension,
// plus the few text and shape helpers every picture uses.
#pragma once

#include <cairo.h>

#include <string>

#include "eisp/render/colour_map.h"

namespace eisp::render {

enum class ImageFormat { png, svg };

// ".png" or ".svg" (case-insensitive); anything else is an eisp::InputError.
ImageFormat image_format_of(const std::string& path);

class Canvas {
 public:
  Canvas(ImageFormat format, double width, double height);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* cr() const { return cr_; }
  double width() const { return width_; }
  double height() const { return height_; }
  // Finishes drawing and returns the encoded file; the canvas cannot be drawn on afterwards.
  std::string encode();
  // encode() and write the result atomically to path.
  void save(const std::string& path);

 private:
  ImageFormat format_;
  double width_, height_;
  std::string svg_bytes_;  // the SVG surface streams into this
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

enum class Align { start, centre, end };

struct TextStyle {
  double size = 12;
  bool bold = false;
  Rgb colour{0.1, 0.1, 0.1};
  Align horizontal = Align::start;
  Align vertical = Align::centre;
};

// Draws UTF-8 text anchored at (x, y) as the style's alignment says; returns its width.
double draw_text(cairo_t* cr, double x, double y, const std::string& text, const TextStyle& style);
double text_width(cairo_t* cr, const std::string& text, double size, bool bold = false);
// The largest size <= max_size at which text fits in width.
double fitting_size(cairo_t* cr, const std::string& text, double width, double max_size, bool bold = false);

void set_colour(cairo_t* cr, Rgb c, double alpha = 1.0);

}  // namespace eisp::render
