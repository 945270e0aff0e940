#pragma once
/// @file
/// Offscreen rendering of the final packed scene with Mesa's OSMesa (software OpenGL): no
/// display, GPU or browser. The view matches the viewer page's opening view: the container's
/// edges and floor, every object at its final pose coloured by property (scene.hpp), flat
/// shaded, and a red line between the two objects of each avoidance pair within d_close.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "opapack/viz/scene.hpp"

namespace opapack::viz {

struct RenderOptions {
  int width = 1200;  ///< pixels
  int height = 900;  ///< pixels
};

/// The rendering as 8-bit RGB, rows top to bottom: [height, width, 3].
/// @throws Error(kUsage) for a size outside 16..8192 pixels; Error(kInternal) when OSMesa
/// cannot make a context.
std::vector<std::uint8_t> render_rgb(const PackedScene& scene, const RenderOptions& options = {});

/// Writes render_rgb() as a PNG file, atomically.
/// @throws Error(kOutput) naming the file when it cannot be written; as render_rgb() otherwise.
void write_png(const PackedScene& scene, const std::filesystem::path& path, const RenderOptions& options = {});

}  // namespace opapack::viz
