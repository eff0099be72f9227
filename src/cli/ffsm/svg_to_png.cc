#include "src/cli/ffsm/svg_to_png.h"

#include <cairo.h>
#include <librsvg/rsvg.h>

#include <cmath>
#include <memory>
#include <stdexcept>

namespace proofline::cli {
namespace {

struct GObjectDeleter {
  void operator()(RsvgHandle* handle) const { g_object_unref(handle); }
};
struct SurfaceDeleter {
  void operator()(cairo_surface_t* surface) const { cairo_surface_destroy(surface); }
};
struct ContextDeleter {
  void operator()(cairo_t* context) const { cairo_destroy(context); }
};

[[noreturn]] void fail(const char* what, GError* error) {
  std::string message = std::string("cannot render the picture as PNG: ") + what;
  if (error) {
    message += ": ";
    message += error->message;
    g_error_free(error);
  }
  throw std::runtime_error(message);
}

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::string render_svg_to_png(const std::string& svg) {
  GError* error = nullptr;
  std::unique_ptr<RsvgHandle, GObjectDeleter> handle(
      rsvg_handle_new_from_data(reinterpret_cast<const guint8*>(svg.data()), svg.size(), &error));
  if (!handle) fail("the SVG does not parse", error);
  gdouble width = 0, height = 0;
  if (!rsvg_handle_get_intrinsic_size_in_pixels(handle.get(), &width, &height) || width < 1 ||
      height < 1) {
    fail("the SVG has no size in pixels", nullptr);
  }
  const int pixels_wide = static_cast<int>(std::ceil(width));
  const int pixels_high = static_cast<int>(std::ceil(height));
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, pixels_wide, pixels_high));
  std::unique_ptr<cairo_t, ContextDeleter> context(cairo_create(surface.get()));
  cairo_set_source_rgb(context.get(), 1, 1, 1);  // opaque white behind the picture
  cairo_paint(context.get());
  const RsvgRectangle viewport{0, 0, width, height};
  if (!rsvg_handle_render_document(handle.get(), context.get(), &viewport, &error)) {
    fail("librsvg could not draw it", error);
  }
  std::string png;
  if (cairo_surface_write_to_png_stream(surface.get(), append_to_string, &png) !=
      CAIRO_STATUS_SUCCESS) {
    fail("cairo could not encode it", nullptr);
  }
  return png;
}

}  // namespace proofline::cli
