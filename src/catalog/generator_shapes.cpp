#include "generator_shapes.hpp"

#include <cmath>
#include <numbers>

#include "opapack/geometry/hull.hpp"

namespace opapack::catalog::families {
namespace s = shapes;
using Eigen::Vector3d;

namespace {

TriangleMesh moved(const TriangleMesh& m, const Eigen::Isometry3d& t) { return m.transformed(t); }

Eigen::Isometry3d along_x(double x0, double y, double z) {
  // z-axis solids turned to lie along +x, starting at x0.
  return Eigen::Isometry3d(Eigen::Translation3d(x0, y, z) * Eigen::AngleAxisd(std::numbers::pi / 2, Vector3d::UnitY()) *
                           Eigen::AngleAxisd(0, Vector3d::UnitZ()));
}

}  // namespace

Pieces box(double l, double w, double h) { return {s::box(l, w, h)}; }

Pieces cylinder(double r, double h, int segments) { return {s::cylinder(r, h, 0, segments)}; }

Pieces lathe(const std::vector<std::pair<double, double>>& profile, int segments) { return s::lathe(profile, segments); }

Pieces bottle(double r, double body_h, double neck_r, double neck_h) {
  return s::lathe({{r, 0}, {r, body_h}, {neck_r, body_h + 0.4 * neck_h}, {neck_r, body_h + neck_h}});
}

Pieces jar(double r, double h, double lid_h) { return s::lathe({{r, 0}, {r, h - lid_h}, {0.97 * r, h - lid_h}, {0.97 * r, h}}); }

Pieces mug(double r, double h, double handle) {
  Pieces p{s::cylinder(r, h)};
  p.push_back(s::box(handle, 0.012, 0.6 * h, Vector3d(r, -0.006, 0.2 * h)));
  return p;
}

Pieces tool(double handle_l, double handle_w, double handle_h, double head_l, double head_w, double head_h) {
  Pieces p;
  p.push_back(s::box(handle_l, handle_w, handle_h, Vector3d(0, -handle_w / 2, -handle_h / 2)));
  p.push_back(s::box(head_l, head_w, head_h, Vector3d(handle_l, -head_w / 2, -head_h / 2)));
  return p;
}

Pieces rod_tool(double handle_r, double handle_l, double shaft_r, double shaft_l) {
  Pieces p;
  p.push_back(moved(s::cylinder(handle_r, handle_l, 0, 16), along_x(0, 0, 0)));
  p.push_back(moved(s::cylinder(shaft_r, shaft_l, 0, 12), along_x(handle_l, 0, 0)));
  return p;
}

Pieces pan(double r, double h, double handle_l) {
  Pieces p{s::cylinder(r, h, 0, 32)};
  p.push_back(s::box(handle_l, 0.025, 0.015, Vector3d(r, -0.0125, h - 0.015)));
  return p;
}

Pieces spray(double r, double h, double head_l) {
  Pieces p{s::cylinder(r, h)};
  p.push_back(s::box(head_l, 0.03, 0.05, Vector3d(-0.015, -0.015, h)));
  return p;
}

Pieces jug(double l, double w, double h) {
  Pieces p{s::box(l, w, h)};
  const double cap_r = std::min(0.02, 0.25 * w);
  p.push_back(moved(s::cylinder(cap_r, 0.025), Eigen::Isometry3d(Eigen::Translation3d(cap_r + 0.01, w / 2, h))));
  p.push_back(s::box(0.3 * l, 0.025, 0.03, Vector3d(0.6 * l, w / 2 - 0.0125, h)));
  return p;
}

Pieces aerosol(double r, double h) {
  return s::lathe({{r, 0}, {r, 0.85 * h}, {0.7 * r, 0.92 * h}, {0.6 * r, 0.92 * h}, {0.6 * r, h}});
}

Pieces bulb(double glass_r, double base_r, double base_h) {
  Pieces p = s::lathe({{base_r, 0}, {base_r, base_h}, {1.3 * base_r, base_h + 0.01}});
  p.push_back(s::ellipsoid(glass_r, glass_r, 1.1 * glass_r, Vector3d(0, 0, base_h + 0.01 + 1.1 * glass_r)));
  return p;
}

Pieces stemmed_glass(double foot_r, double stem_h, double bowl_r, double bowl_h) {
  return s::lathe({{foot_r, 0}, {foot_r, 0.005}, {0.006, 0.005}, {0.006, 0.005 + stem_h}, {0.5 * bowl_r, 0.005 + stem_h},
                   {bowl_r, 0.005 + stem_h + bowl_h}});
}

Pieces clamp(double size, double thickness) {
  Pieces p;
  p.push_back(s::box(size, thickness, thickness));                                          // lower jaw
  p.push_back(s::box(thickness, thickness, size - 2 * thickness, Vector3d(0, 0, thickness)));  // spine
  p.push_back(s::box(size, thickness, thickness, Vector3d(0, 0, size - thickness)));        // upper jaw
  return p;
}

Pieces tube(double l, double w, double h) {
  std::vector<Vector3d> points;
  for (double y : {-w / 2, w / 2}) {
    for (double z : {-h / 2, h / 2}) points.emplace_back(0, y, z);
    for (double z : {-0.002, 0.002}) points.emplace_back(l, 1.15 * y, z);
  }
  return {geometry::convex_hull(points, "tube").mesh};
}

Pieces loaf(double l, double w, double h_box, double h_dome) {
  Pieces p{s::box(l, w, h_box)};
  std::vector<Vector3d> dome;
  for (int a = 0; a <= 8; ++a) {
    for (int b = 0; b < 16; ++b) {
      const double polar = std::numbers::pi / 2 * a / 8, azimuth = 2 * std::numbers::pi * b / 16;
      // A half-ellipsoid over the rectangle's inscribed ellipse, clipped to the box top.
      dome.emplace_back(l / 2 + l / 2 * std::cos(polar) * std::cos(azimuth), w / 2 + w / 2 * std::cos(polar) * std::sin(azimuth),
                        h_box + h_dome * std::sin(polar));
    }
  }
  p.push_back(geometry::convex_hull(dome, "loaf").mesh);
  return p;
}

Pieces produce(double rx, double ry, double rz, double noise, Rng& rng) {
  std::vector<Vector3d> points;
  const int rings = 8, segments = 14;
  points.emplace_back(0, 0, -rz * (1 + noise * rng.uniform(-1, 1)));
  points.emplace_back(0, 0, rz * (1 + noise * rng.uniform(-1, 1)));
  for (int r = 1; r < rings; ++r) {
    const double polar = std::numbers::pi * r / rings;
    for (int k = 0; k < segments; ++k) {
      const double a = 2 * std::numbers::pi * k / segments;
      const double f = 1 + noise * rng.uniform(-1, 1);
      points.emplace_back(f * rx * std::sin(polar) * std::cos(a), f * ry * std::sin(polar) * std::sin(a), -f * rz * std::cos(polar));
    }
  }
  return {geometry::convex_hull(points, "produce").mesh};
}

Pieces drill(double k) {
  Pieces p;
  p.push_back(s::box(0.07 * k, 0.06 * k, 0.18 * k));                                          // grip and battery
  p.push_back(s::box(0.15 * k, 0.06 * k, 0.07 * k, Vector3d(0.07 * k, 0, 0.11 * k)));          // motor body
  p.push_back(moved(s::cylinder(0.018 * k, 0.03 * k, 0, 16), along_x(0.22 * k, 0.03 * k, 0.145 * k)));  // chuck
  p.push_back(moved(s::cylinder(0.004 * k, 0.05 * k, 0, 8), along_x(0.25 * k, 0.03 * k, 0.145 * k)));   // bit
  return p;
}

Pieces scissors(double length) {
  Pieces p;
  p.push_back(s::box(0.4 * length, 0.08, 0.012, Vector3d(0, -0.04, 0)));
  p.push_back(s::box(0.6 * length, 0.022, 0.006, Vector3d(0.4 * length, -0.011, 0.003)));
  return p;
}

}  // namespace opapack::catalog::families
