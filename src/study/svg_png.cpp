// SVG text to PNG bytes (include/aramis/study/svg_png.hpp): librsvg renders, cairo encodes.
#include "aramis/study/svg_png.hpp"

#include <cairo.h>
#include <librsvg/rsvg.h>

#include <cmath>
#include <memory>
#include <utility>

#include "aramis/io/csv.hpp"

namespace aramis::study {

namespace {

struct HandleFree {
  void operator()(RsvgHandle* h) const { g_object_unref(h); }
};
struct SurfaceFree {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextFree {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using Handle = std::unique_ptr<RsvgHandle, HandleFree>;
using Surface = std::unique_ptr<cairo_surface_t, SurfaceFree>;
using Context = std::unique_ptr<cairo_t, ContextFree>;

constexpr double kMaxSide = 16384.0;

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw io::OutputError(file + ": cannot render the figure as PNG: " + what);
}

// The message of a GError, which it frees.
std::string takeMessage(GError* error) {
  const std::string message = error && error->message ? error->message : "unknown error";
  if (error) g_error_free(error);
  return message;
}

Handle parse(const std::string& svg, const std::string& file) {
  GError* error = nullptr;
  Handle h(rsvg_handle_new_from_data(reinterpret_cast<const guint8*>(svg.data()), svg.size(), &error));
  if (!h) fail(file, "the SVG does not parse: " + takeMessage(error));
  return h;
}

// The SVG's width and height in pixels, whole (rounded up).
std::pair<int, int> pixelSize(RsvgHandle* h, const std::string& file) {
  double w = 0.0, hgt = 0.0;
  if (!rsvg_handle_get_intrinsic_size_in_pixels(h, &w, &hgt)) fail(file, "the SVG has no width and height in pixels");
  if (!(w >= 1.0 && w <= kMaxSide && hgt >= 1.0 && hgt <= kMaxSide)) fail(file, "the SVG's size is out of range");
  return {static_cast<int>(std::ceil(w)), static_cast<int>(std::ceil(hgt))};
}

void render(RsvgHandle* h, cairo_surface_t* surface, std::pair<int, int> size, const std::string& file) {
  const Context cr(cairo_create(surface));
  cairo_set_source_rgb(cr.get(), 1.0, 1.0, 1.0);
  cairo_paint(cr.get());
  const RsvgRectangle viewport{0.0, 0.0, static_cast<double>(size.first), static_cast<double>(size.second)};
  GError* error = nullptr;
  if (!rsvg_handle_render_document(h, cr.get(), &viewport, &error)) fail(file, takeMessage(error));
  if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) fail(file, cairo_status_to_string(cairo_status(cr.get())));
  cairo_surface_flush(surface);
}

cairo_status_t appendBytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::string svgToPng(const std::string& svg, const std::string& file) {
  const Handle h = parse(svg, file);
  const std::pair<int, int> size = pixelSize(h.get(), file);
  const Surface surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, size.first, size.second));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    fail(file, cairo_status_to_string(cairo_surface_status(surface.get())));
  render(h.get(), surface.get(), size, file);
  std::string png;
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface.get(), appendBytes, &png);
  if (status != CAIRO_STATUS_SUCCESS) fail(file, cairo_status_to_string(status));
  return png;
}

}  // namespace aramis::study
