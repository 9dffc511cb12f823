// Cairo surfaces for PNG and SVG output and the text helpers (see canvas.h).
#include "eisp/render/canvas.h"

#include <cairo-svg.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "eisp/input_error.h"
#include "output_file.h"

namespace eisp::render {
namespace {

constexpr const char* kFontFamily = "DejaVu Sans";

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void select_font(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

}  // namespace

ImageFormat image_format_of(const std::string& path) {
  std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (ext == ".png") return ImageFormat::png;
  if (ext == ".svg") return ImageFormat::svg;
  throw InputError("", "'" + path + "': picture files must end in .png or .svg");
}

Canvas::Canvas(ImageFormat format, double width, double height)
    : format_(format), width_(std::ceil(width)), height_(std::ceil(height)) {
  if (format_ == ImageFormat::png) {
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(width_), static_cast<int>(height_));
  } else {
    surface_ = cairo_svg_surface_create_for_stream(append_to_string, &svg_bytes_, width_, height_);
    // Pixel units, so that the SVG and the PNG of one picture have the same size.
    cairo_svg_surface_set_document_unit(surface_, CAIRO_SVG_UNIT_PX);
  }
  cr_ = cairo_create(surface_);
  if (cairo_status(cr_) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string("cairo: ") + cairo_status_to_string(cairo_status(cr_)));
  // A white page: a PNG would otherwise be transparent, which most viewers show as black.
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
}

Canvas::~Canvas() {
  if (cr_) cairo_destroy(cr_);
  if (surface_) cairo_surface_destroy(surface_);
}

std::string Canvas::encode() {
  cairo_surface_flush(surface_);
  if (format_ == ImageFormat::svg) {
    cairo_surface_finish(surface_);
    return svg_bytes_;
  }
  std::string png;
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface_, append_to_string, &png);
  if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error(std::string("cairo: ") + cairo_status_to_string(status));
  return png;
}

void Canvas::save(const std::string& path) {
  write_output_file(path, encode());
}

void set_colour(cairo_t* cr, Rgb c, double alpha) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

double text_width(cairo_t* cr, const std::string& text, double size, bool bold) {
  select_font(cr, size, bold);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  return ext.x_advance;
}

double fitting_size(cairo_t* cr, const std::string& text, double width, double max_size, bool bold) {
  const double w = text_width(cr, text, max_size, bold);
  return w <= width || w <= 0 ? max_size : max_size * width / w;
}

double draw_text(cairo_t* cr, double x, double y, const std::string& text, const TextStyle& style) {
  select_font(cr, style.size, style.bold);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  cairo_font_extents_t font;
  cairo_font_extents(cr, &font);
  double left = x;
  if (style.horizontal == Align::centre) left -= ext.x_advance / 2;
  if (style.horizontal == Align::end) left -= ext.x_advance;
  // Vertical alignment uses the font's ascent, not the glyphs', so that rows of text line up.
  double baseline = y;
  if (style.vertical == Align::start) baseline += font.ascent;
  if (style.vertical == Align::centre) baseline += (font.ascent - font.descent) / 2;
  if (style.vertical == Align::end) baseline -= font.descent;
  set_colour(cr, style.colour);
  cairo_move_to(cr, left, baseline);
  cairo_show_text(cr, text.c_str());
  cairo_new_path(cr);
  return ext.x_advance;
}

}  // namespace eisp::render
