// The small built-in set: a few dozen parametric everyday objects over the three subsets, so
// every command runs with no files. Each is a union of non-overlapping convex pieces.
#include <functional>
#include <sstream>

#include "opapack/catalog/catalog.hpp"
#include "opapack/catalog/shapes.hpp"

namespace opapack::catalog {
namespace {

using Eigen::Vector3d;
using geometry::TriangleMesh;
using Pieces = std::vector<TriangleMesh>;
namespace s = shapes;
constexpr double cm = 0.01;

// Labels from a space-separated list of flag names, following the labelling guide.
properties::Properties labels(const std::string& flags, int level, const std::string& outer, const std::string& inner) {
  properties::Properties p;
  std::istringstream words(flags);
  for (std::string w; words >> w;) p.set(*properties::flag_from_name(w), true);
  p.density_level = level;
  p.outer_material = outer;
  p.inner_material = inner;
  return p;
}

struct Spec {
  const char* id;
  const char* name;
  const char* category;
  const char* subset;
  properties::Properties props;
  std::function<Pieces()> build;
};

Pieces one(TriangleMesh m) { return Pieces{std::move(m)}; }

// A tool: a handle box with a head box on its end (hammer, screwdriver shaft, knife blade).
Pieces handle_and_head(double handle_l, double handle_w, double handle_h, double head_l, double head_w, double head_h) {
  Pieces p;
  p.push_back(s::box(handle_l, handle_w, handle_h, Vector3d(0, (head_w - handle_w) / 2, (head_h - handle_h) / 2)));
  p.push_back(s::box(head_l, head_w, head_h, Vector3d(handle_l, 0, 0)));
  return p;
}

Pieces mug(double r, double h, double handle) {
  Pieces p;
  p.push_back(s::cylinder(r, h));
  p.push_back(s::box(handle, 1.2 * cm, 0.6 * h, Vector3d(r, -0.6 * cm, 0.2 * h)));
  return p;
}

Pieces bottle(double r, double body_h, double neck_r, double neck_h) {
  return s::lathe({{r, 0}, {r, body_h}, {neck_r, body_h + 0.4 * neck_h}, {neck_r, body_h + neck_h}});
}

Pieces bulb() {
  Pieces p = s::lathe({{1.3 * cm, 0}, {1.3 * cm, 2.5 * cm}, {1.8 * cm, 3.5 * cm}});
  p.push_back(s::ellipsoid(3.0 * cm, 3.0 * cm, 3.2 * cm, Vector3d(0, 0, 6.7 * cm)));
  return p;
}

Pieces drill() {
  Pieces p;
  p.push_back(s::box(7 * cm, 6 * cm, 18 * cm));                                       // grip and battery
  p.push_back(s::box(17 * cm, 6 * cm, 7 * cm, Vector3d(7 * cm, 0, 11 * cm)));          // motor body
  p.push_back(s::cylinder(0.5 * cm, 6 * cm, 0, 12).transformed(
      Eigen::Isometry3d(Eigen::Translation3d(24 * cm, 3 * cm, 14.5 * cm) * Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()))));
  return p;
}

const std::vector<Spec>& specs() {
  static const std::vector<Spec> table = {
      // kitchen
      {"soup_can", "can of tomato soup", "can", "kitchen", labels("edible", 2, "steel", "water"), [] { return one(s::cylinder(3.4 * cm, 10.2 * cm)); }},
      {"tuna_can", "can of tuna", "can", "kitchen", labels("edible", 2, "steel", "water"), [] { return one(s::cylinder(4.3 * cm, 3.4 * cm)); }},
      {"cereal_box", "box of corn flakes", "cereal box", "kitchen", labels("fragile edible", 1, "cardboard", "biscuit"), [] { return one(s::box(19 * cm, 7 * cm, 27 * cm)); }},
      {"cracker_box", "box of crackers", "cracker box", "kitchen", labels("fragile edible", 1, "cardboard", "biscuit"), [] { return one(s::box(16 * cm, 6 * cm, 21 * cm)); }},
      {"jam_jar", "glass jar of jam", "jar", "kitchen", labels("fragile edible", 3, "glass", "fruits"), [] { return s::lathe({{3.5 * cm, 0}, {3.5 * cm, 8 * cm}, {3.1 * cm, 9.5 * cm}}); }},
      {"egg_carton", "carton of six eggs", "eggs", "kitchen", labels("fragile edible", 1, "cardboard", "water"), [] { return one(s::box(15.5 * cm, 10.5 * cm, 7 * cm)); }},
      {"apple", "apple", "fruit", "kitchen", labels("soft fragile edible", 2, "fruits", "fruits"), [] { return one(s::ellipsoid(3.8 * cm, 3.8 * cm, 3.5 * cm)); }},
      {"bread_loaf", "loaf of bread", "bread", "kitchen", labels("soft fragile edible", 1, "bread", "bread"), [] { return one(s::box(24 * cm, 11 * cm, 10 * cm)); }},
      {"ceramic_mug", "ceramic mug", "mug", "kitchen", labels("fragile", 4, "ceramic", "air"), [] { return mug(4 * cm, 9.5 * cm, 2.5 * cm); }},
      {"chef_knife", "chef's knife", "knife", "kitchen", labels("sharp", 5, "steel", "steel"), [] { return handle_and_head(11 * cm, 2.2 * cm, 1.6 * cm, 19 * cm, 4 * cm, 0.3 * cm); }},
      {"table_fork", "steel table fork", "fork", "kitchen", labels("sharp", 5, "steel", "steel"), [] { return handle_and_head(12 * cm, 1.2 * cm, 0.3 * cm, 6 * cm, 2.5 * cm, 0.3 * cm); }},
      {"dinner_plate", "porcelain dinner plate", "plate", "kitchen", labels("fragile", 4, "ceramic", "ceramic"), [] { return one(s::frustum(9 * cm, 12 * cm, 2.2 * cm, 0, 32)); }},
      {"olive_oil", "glass bottle of olive oil", "oil", "kitchen", labels("fragile edible flammable", 3, "glass", "water"), [] { return bottle(3.2 * cm, 18 * cm, 1.4 * cm, 7 * cm); }},
      {"milk_carton", "1 L carton of milk", "carton", "kitchen", labels("edible", 2, "paper", "water"), [] { return one(s::box(7 * cm, 7 * cm, 19.5 * cm)); }},
      // hardware and stationery
      {"claw_hammer", "claw hammer", "hammer", "hardware_stationery", labels("sharp", 5, "steel", "steel"), [] { return handle_and_head(24 * cm, 2.8 * cm, 2.2 * cm, 3 * cm, 12 * cm, 2.8 * cm); }},
      {"screwdriver", "flat-head screwdriver", "screwdriver", "hardware_stationery", labels("sharp", 5, "steel", "plastic"), [] { return handle_and_head(10 * cm, 3 * cm, 3 * cm, 12 * cm, 0.7 * cm, 0.7 * cm); }},
      {"cordless_drill", "cordless drill", "drill", "hardware_stationery", labels("sharp", 5, "plastic", "steel"), [] { return drill(); }},
      {"wrench", "adjustable wrench", "wrench", "hardware_stationery", labels("", 5, "steel", "steel"), [] { return handle_and_head(16 * cm, 2.2 * cm, 1 * cm, 4 * cm, 5 * cm, 1.4 * cm); }},
      {"screw_box", "box of steel screws", "box of screws", "hardware_stationery", labels("sharp", 5, "cardboard", "steel"), [] { return one(s::box(10 * cm, 6 * cm, 4 * cm)); }},
      {"duct_tape", "roll of duct tape", "tape", "hardware_stationery", labels("", 2, "plastic", "paper"), [] { return one(s::cylinder(5.5 * cm, 5 * cm)); }},
      {"glue_bottle", "bottle of wood glue", "glue", "hardware_stationery", labels("household_chemical", 2, "plastic", "water"), [] { return bottle(2.5 * cm, 12 * cm, 0.8 * cm, 3 * cm); }},
      {"paint_tin", "tin of wall paint", "paint tin", "hardware_stationery", labels("household_chemical", 2, "steel", "water"), [] { return one(s::cylinder(8.5 * cm, 11 * cm, 0, 32)); }},
      {"stapler", "desk stapler", "stapler", "hardware_stationery", labels("", 5, "steel", "steel"), [] { return one(s::box(15 * cm, 4 * cm, 6 * cm)); }},
      {"scissors", "pair of scissors", "scissors", "hardware_stationery", labels("sharp", 5, "steel", "plastic"), [] { return handle_and_head(8 * cm, 8 * cm, 1.2 * cm, 12 * cm, 2.4 * cm, 0.6 * cm); }},
      {"notebook", "A5 notebook", "notebook", "hardware_stationery", labels("", 2, "paper", "paper"), [] { return one(s::box(21 * cm, 14.8 * cm, 1.5 * cm)); }},
      {"light_bulb", "incandescent light bulb", "light bulb", "hardware_stationery", labels("fragile", 3, "glass", "air"), [] { return bulb(); }},
      {"marker", "permanent marker", "marker", "hardware_stationery", labels("", 2, "plastic", "plastic"), [] { return one(s::cylinder(0.9 * cm, 13.5 * cm, 0, 12)); }},
      // daily necessities
      {"bleach_jug", "2 L jug of bleach", "bleach", "daily_necessities", labels("household_chemical", 2, "plastic", "water"), [] {
         Pieces p{s::box(11 * cm, 8 * cm, 22 * cm)};
         p.push_back(s::cylinder(1.8 * cm, 3 * cm, 22 * cm).transformed(Eigen::Isometry3d(Eigen::Translation3d(5.5 * cm, 4 * cm, 0))));
         return p; }},
      {"glass_cleaner", "spray bottle of glass cleaner", "spray", "daily_necessities", labels("household_chemical", 2, "plastic", "water"), [] { return bottle(3.8 * cm, 19 * cm, 1.5 * cm, 6 * cm); }},
      {"hairspray", "aerosol can of hairspray", "aerosol", "daily_necessities", labels("flammable", 2, "steel", "water"), [] { return s::lathe({{3 * cm, 0}, {3 * cm, 18 * cm}, {2 * cm, 20 * cm}}); }},
      {"sponge", "kitchen sponge", "sponge", "daily_necessities", labels("soft", 1, "synthetic", "air"), [] { return one(s::box(11 * cm, 7 * cm, 4 * cm)); }},
      {"soap_bar", "bar of soap", "soap", "daily_necessities", labels("", 2, "plastic", "water"), [] { return one(s::box(9 * cm, 6 * cm, 3 * cm)); }},
      {"shampoo", "bottle of shampoo", "shampoo", "daily_necessities", labels("", 2, "plastic", "water"), [] { return one(s::box(7 * cm, 4 * cm, 19 * cm)); }},
      {"toothpaste", "tube of toothpaste", "toothpaste", "daily_necessities", labels("", 2, "plastic", "water"), [] { return one(s::box(19 * cm, 4.5 * cm, 3.5 * cm)); }},
      {"pill_bottle", "bottle of ibuprofen tablets", "pill bottle", "daily_necessities", labels("medicine", 2, "plastic", "plastic"), [] { return one(s::cylinder(2.2 * cm, 7.5 * cm)); }},
      {"medicine_box", "box of cold medicine", "medicine box", "daily_necessities", labels("medicine", 1, "cardboard", "plastic"), [] { return one(s::box(12 * cm, 6 * cm, 2.5 * cm)); }},
      {"bandages", "box of adhesive bandages", "bandages", "daily_necessities", labels("medicine", 1, "cardboard", "synthetic"), [] { return one(s::box(9.5 * cm, 7.5 * cm, 3 * cm)); }},
      {"pillar_candle", "pillar candle", "candle", "daily_necessities", labels("soft fragile ignition flammable", 2, "wax", "wax"), [] { return one(s::cylinder(3.5 * cm, 10 * cm)); }},
      {"lighter", "disposable lighter", "lighter", "daily_necessities", labels("ignition", 2, "plastic", "plastic"), [] { return one(s::box(2.5 * cm, 1.2 * cm, 8 * cm)); }},
      {"matches", "box of matches", "matches", "daily_necessities", labels("ignition flammable", 1, "cardboard", "wood"), [] { return one(s::box(5.5 * cm, 3.5 * cm, 1.6 * cm)); }},
      {"hand_towel", "folded hand towel", "towel", "daily_necessities", labels("soft", 1, "synthetic", "air"), [] { return one(s::box(20 * cm, 15 * cm, 5 * cm)); }},
      {"toy_ball", "inflated toy ball", "toy", "daily_necessities", labels("soft", 1, "plastic", "air"), [] { return one(s::ellipsoid(6.5 * cm, 6.5 * cm, 6.5 * cm, Vector3d::Zero(), 10, 20)); }},
      {"batteries", "pack of AA batteries", "batteries", "daily_necessities", labels("", 5, "steel", "steel"), [] { return one(s::box(6 * cm, 1.5 * cm, 10 * cm)); }},
  };
  return table;
}

}  // namespace

Catalog builtin_catalog() {
  Catalog catalog;
  for (const Spec& spec : specs()) {
    CatalogObject object;
    object.id = spec.id;
    object.name = spec.name;
    object.category = spec.category;
    object.subset = spec.subset;
    object.source = "builtin";
    object.properties = spec.props;
    object.convex_parts = spec.build();
    for (const auto& part : object.convex_parts) object.mesh.append(part);
    object.decomposition = Decomposition::kConstructed;
    finalize_object(object);
    catalog.add(std::move(object));
  }
  return catalog;
}

}  // namespace opapack::catalog
