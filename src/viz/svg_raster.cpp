#include <librsvg/rsvg.h>

#include <cmath>

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"
#include "opapack/viz/svg_plot.hpp"

namespace opapack::viz {

void write_svg_as_png(const std::string& svg, const std::filesystem::path& path, double scale) {
  if (!(scale > 0.0 && scale <= 8.0)) throw_usage("png scale " + std::to_string(scale) + " must be in (0, 8]");
  GError* error = nullptr;
  RsvgHandle* handle = rsvg_handle_new_from_data(reinterpret_cast<const guint8*>(svg.data()), svg.size(), &error);
  if (handle == nullptr) {
    const std::string message = error != nullptr ? error->message : "unknown error";
    if (error != nullptr) g_error_free(error);
    throw_internal("plot SVG does not parse: " + message);
  }
  gdouble width = 0, height = 0;
  if (!rsvg_handle_get_intrinsic_size_in_pixels(handle, &width, &height)) {
    g_object_unref(handle);
    throw_internal("plot SVG has no size in pixels");
  }
  const int w = static_cast<int>(std::ceil(width * scale)), h = static_cast<int>(std::ceil(height * scale));
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  cairo_t* cr = cairo_create(surface);
  const RsvgRectangle viewport{0, 0, static_cast<double>(w), static_cast<double>(h)};
  const bool drawn = rsvg_handle_render_document(handle, cr, &viewport, &error);
  cairo_destroy(cr);
  g_object_unref(handle);
  if (!drawn) {
    const std::string message = error != nullptr ? error->message : "unknown error";
    if (error != nullptr) g_error_free(error);
    cairo_surface_destroy(surface);
    throw_internal("plot SVG does not render: " + message);
  }
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  try {
    write_file_atomic(path, [&](const std::filesystem::path& temporary) {
      status = cairo_surface_write_to_png(surface, temporary.c_str());
      if (status != CAIRO_STATUS_SUCCESS) throw_output(path.string(), std::string("cannot write the PNG file: ") + cairo_status_to_string(status));
    });
  } catch (...) {
    cairo_surface_destroy(surface);
    throw;
  }
  cairo_surface_destroy(surface);
}

}  // namespace opapack::viz
