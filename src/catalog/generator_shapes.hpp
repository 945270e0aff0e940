#pragma once
// Composite shape families for the generator. Every family returns non-overlapping convex
// pieces (touching faces at most), so the concatenated surface bounds the union exactly.
// Sizes are in metres.

#include <vector>

#include "opapack/catalog/shapes.hpp"
#include "opapack/core/rng.hpp"

namespace opapack::catalog::families {

using geometry::TriangleMesh;
using Pieces = std::vector<TriangleMesh>;

Pieces box(double l, double w, double h);
Pieces cylinder(double r, double h, int segments = 24);
/// A lathe solid from (radius, z) pairs with increasing z.
Pieces lathe(const std::vector<std::pair<double, double>>& profile, int segments = 24);
/// Body, shoulder and neck.
Pieces bottle(double r, double body_h, double neck_r, double neck_h);
/// Body and a slightly narrower lid.
Pieces jar(double r, double h, double lid_h);
/// Cylinder with a box handle on its side.
Pieces mug(double r, double h, double handle);
/// A handle box along x followed by a head box, centred on the same axis.
Pieces tool(double handle_l, double handle_w, double handle_h, double head_l, double head_w, double head_h);
/// A cylindrical handle along x followed by a thin cylindrical shaft (screwdrivers, awls).
Pieces rod_tool(double handle_r, double handle_l, double shaft_r, double shaft_l);
/// A pan: a short wide cylinder with a handle box.
Pieces pan(double r, double h, double handle_l);
/// A spray bottle: a cylinder with a trigger head box on top.
Pieces spray(double r, double h, double head_l);
/// A jug: a box body with a cap cylinder and a handle bar on top.
Pieces jug(double l, double w, double h);
/// An aerosol can: cylinder, shoulder, cap.
Pieces aerosol(double r, double h);
/// A light bulb: a screw base and a glass ellipsoid.
Pieces bulb(double glass_r, double base_r, double base_h);
/// A stemmed glass: foot, stem and bowl.
Pieces stemmed_glass(double foot_r, double stem_h, double bowl_r, double bowl_h);
/// A C-clamp: two jaws joined by a spine.
Pieces clamp(double size, double thickness);
/// A tube (toothpaste, glue): a rectangle tapering to a flat seam.
Pieces tube(double l, double w, double h);
/// A loaf: a box with a half-ellipsoid dome.
Pieces loaf(double l, double w, double h_box, double h_dome);
/// A fruit or vegetable: an ellipsoid with seeded radial noise (convex by construction).
Pieces produce(double rx, double ry, double rz, double noise, Rng& rng);
/// A cordless drill: grip, motor body and chuck, scaled.
Pieces drill(double scale);
/// A pair of scissors: a handle block and a blade.
Pieces scissors(double length);

}  // namespace opapack::catalog::families
