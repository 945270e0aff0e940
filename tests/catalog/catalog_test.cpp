#include <gtest/gtest.h>

#include <set>

#include "opapack/catalog/catalog.hpp"
#include "opapack/catalog/catalog_io.hpp"
#include "opapack/catalog/decomposition.hpp"
#include "opapack/catalog/generator.hpp"
#include "opapack/catalog/orientation_cache.hpp"
#include "opapack/catalog/shapes.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/version.hpp"
#include "opapack/geometry/mesh_io.hpp"
#include "opapack/geometry/validation.hpp"
#include "test_support.hpp"

namespace opapack::catalog {
namespace {

using geometry::TriangleMesh;

// An L-shaped prism (3 x 3 cm outline, 1 cm thick arms, 2 cm tall) as one closed surface.
TriangleMesh l_prism() {
  const double outline[6][2] = {{0, 0}, {0.03, 0}, {0.03, 0.01}, {0.01, 0.01}, {0.01, 0.03}, {0, 0.03}};
  TriangleMesh mesh;
  for (double z : {0.0, 0.02}) {
    for (const auto& p : outline) mesh.vertices.emplace_back(p[0], p[1], z);
  }
  const int cap[4][3] = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}};
  for (const auto& t : cap) {
    mesh.faces.push_back({t[0], t[2], t[1]});          // bottom faces down
    mesh.faces.push_back({t[0] + 6, t[1] + 6, t[2] + 6});  // top faces up
  }
  for (int k = 0; k < 6; ++k) {
    const int a = k, b = (k + 1) % 6;
    mesh.faces.push_back({a, b, b + 6});
    mesh.faces.push_back({a, b + 6, a + 6});
  }
  return mesh;
}

// Random points inside convex piece `a` (convex combinations of its vertices); true when one is
// inside `b` by more than 10 um.
bool overlaps(const TriangleMesh& a, const TriangleMesh& b) {
  Rng rng(7);
  const auto hull = geometry::convex_hull(b.vertices, "b");
  for (int k = 0; k < 200; ++k) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    double total = 0;
    for (const auto& v : a.vertices) {
      const double w = -std::log(1 - rng.uniform01());
      p += w * v;
      total += w;
    }
    p /= total;
    bool inside = true;
    for (const auto& f : hull.facets) inside = inside && f.normal.dot(p) < f.offset - 1e-5;
    if (inside) return true;
  }
  return false;
}

const Catalog& builtin() {
  static const Catalog catalog = builtin_catalog();
  return catalog;
}

TEST(Builtin, EveryObjectIsValidWatertightWithExactParts) {
  const Catalog& catalog = builtin();
  std::set<std::string> ids, names;
  for (const auto& o : catalog.objects()) {
    EXPECT_TRUE(ids.insert(o.id).second) << o.id;
    EXPECT_FALSE(o.name.empty()) << o.id;
    EXPECT_EQ(o.name.find('{'), std::string::npos) << o.id << ": " << o.name;
    const auto report = geometry::validate_mesh(o.mesh, o.id);
    EXPECT_TRUE(report.watertight()) << o.id;
    EXPECT_TRUE(report.warnings.empty()) << o.id << ": " << (report.warnings.empty() ? "" : report.warnings[0]);
    EXPECT_EQ(o.decomposition, Decomposition::kConstructed);
    // The mesh is the union of the convex pieces: each piece is convex and no two overlap (points
    // inside one piece are never strictly inside another), so the pieces cover it exactly.
    for (std::size_t a = 0; a < o.convex_parts.size(); ++a) {
      const auto& piece = o.convex_parts[a];
      const auto hull = geometry::convex_hull(piece.vertices, o.id);
      EXPECT_NEAR(hull.volume_m3(), geometry::surface_mass_properties(piece).volume_m3, 1e-9) << o.id << ": a piece is not convex";
      for (std::size_t b = 0; b < o.convex_parts.size(); ++b) {
        if (b != a) {
          EXPECT_FALSE(overlaps(piece, o.convex_parts[b])) << o.id << ": pieces " << a << " and " << b << " overlap";
        }
      }
    }
    EXPECT_FALSE(o.poses.empty()) << o.id;
    EXPECT_NEAR(o.weight_kg, o.mass.volume_m3 * properties::mean_density_kg_m3(o.properties.density_level), 1e-12);
  }
  EXPECT_GE(catalog.size(), 1000u);
}

TEST(Builtin, EachSubsetReachesItsCountFromEnoughCategories) {
  const Catalog& catalog = builtin();
  EXPECT_GE(catalog.subset_indices("kitchen").size(), 480u);
  EXPECT_GE(catalog.subset_indices("hardware_stationery").size(), 290u);
  EXPECT_GE(catalog.subset_indices("daily_necessities").size(), 220u);
  EXPECT_EQ(catalog.subset_indices("all").size(), catalog.size());
  std::set<std::string> categories;
  for (const auto& o : catalog.objects()) categories.insert(o.category);
  EXPECT_GE(categories.size(), 150u);
  int listed = 0;
  for (const auto& c : generator_categories()) listed += c.count;
  EXPECT_EQ(static_cast<std::size_t>(listed), catalog.size());
  EXPECT_THROW(catalog.subset_indices("garden"), Error);
}

TEST(Builtin, LabelsFollowTheGuide) {
  for (const auto& o : builtin().objects()) {
    const auto& p = o.properties;
    const auto* outer = properties::find_material(p.outer_material);
    const auto* inner = properties::find_material(p.inner_material);
    ASSERT_NE(outer, nullptr) << o.id;
    ASSERT_NE(inner, nullptr) << o.id;
    // Category rules: where the category fixes a label, every instance has it.
    const std::set<std::string> sharp = {"kitchen knife", "fork", "grater", "peeler", "skewers", "claw hammer", "mallet",
                                         "screwdriver", "screwdriver set", "cordless drill", "drill bits", "wire cutters",
                                         "utility knife", "hand saw", "chisel", "screw box", "nail box", "staples",
                                         "scissors", "pencils", "drawing compass", "razor", "sewing kit", "nail clippers"};
    const std::set<std::string> chemical = {"glue bottle", "super glue", "paint tin", "spray paint", "lubricant", "solvent",
                                            "detergent jug", "bleach jug", "dish soap", "cleaner spray", "insecticide",
                                            "disinfectant wipes", "laundry pods", "lighter fluid", "nail polish remover", "oven cleaner"};
    const std::set<std::string> ignition = {"pillar candle", "jar candle", "tealights", "lighter", "matches", "kitchen matches", "blowtorch"};
    const std::set<std::string> medicine = {"pill bottle", "medicine box", "cough syrup", "eye drops", "ointment",
                                            "bandages", "first aid kit", "thermometer", "vitamins", "rubbing alcohol", "antacid", "workshop first aid"};
    const std::set<std::string> produce = {"apple", "citrus", "stone fruit", "pear", "tropical fruit", "banana", "tomato",
                                           "root vegetable", "long vegetable", "melon"};
    if (sharp.count(o.category)) {
      EXPECT_TRUE(p.sharp) << o.id;
    }
    if (chemical.count(o.category)) {
      EXPECT_TRUE(p.household_chemical) << o.id;
    }
    if (ignition.count(o.category)) {
      EXPECT_TRUE(p.ignition && p.flammable == (o.category != "lighter")) << o.id;
    }
    if (o.category == "gas lighter") {
      EXPECT_TRUE(p.ignition) << o.id;
    }
    if (medicine.count(o.category)) {
      EXPECT_TRUE(p.medicine) << o.id;
    }
    if (produce.count(o.category)) {
      EXPECT_TRUE(p.edible && p.soft && p.fragile) << o.id;
    }
    if (o.category == "pet food can") {
      EXPECT_FALSE(p.edible) << o.id;
    }
    if (o.category == "aerosol" || o.category == "deodorant" || o.category == "spray paint") {
      EXPECT_TRUE(p.flammable) << o.id;
    }
    // Material rules: a glass, ceramic, clay or wax shell is fragile.
    if (outer->fragile) {
      EXPECT_TRUE(p.fragile) << o.id << " " << o.name;
    }
    // Density: the dominant material's level; hollow and air-filled objects are lighter.
    const bool matches = p.density_level == outer->density_level || p.density_level == inner->density_level;
    const bool lighter = p.inner_material == "air" || p.density_level < std::max(outer->density_level, inner->density_level);
    EXPECT_TRUE(matches || lighter) << o.id << " level " << p.density_level;
    EXPECT_FALSE(p.medicine && p.edible) << o.id;
  }
}

TEST(Builtin, EveryObjectFitsTheDefaultContainer) {
  for (const auto& o : builtin().objects()) {
    bool fits = false;
    for (const auto& orientation : o.orientations(0.01)) {
      fits = fits || (orientation.maps.nx <= 32 && orientation.maps.ny <= 32 && orientation.maps.height_m <= 0.30f);
    }
    EXPECT_TRUE(fits) << o.id;
  }
}

TEST(Builtin, GenerationIsDeterministicAndThreadIndependent) {
  const auto one = generate_objects(1);
  const auto& two = builtin().objects();
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].id, two[i].id);
    EXPECT_EQ(one[i].name, two[i].name);
    EXPECT_EQ(one[i].mesh.vertices, two[i].mesh.vertices) << one[i].id;
    EXPECT_EQ(one[i].properties, two[i].properties) << one[i].id;
    EXPECT_EQ(one[i].weight_kg, two[i].weight_kg) << one[i].id;
  }
}

TEST(Builtin, SequencesHoldAvoidancePairsAndFragileObjects) {
  const Catalog& catalog = builtin();
  for (const char* subset : {"kitchen", "hardware_stationery", "daily_necessities"}) {
    const auto pool = catalog.subset_indices(subset);
    Rng rng(3);
    int with_pair = 0, with_fragile = 0;
    for (int t = 0; t < 100; ++t) {
      std::vector<std::size_t> seq(100);
      for (auto& s : seq) s = pool[rng.uniform_index(pool.size())];
      bool pair = false;
      int fragile = 0;
      for (std::size_t a = 0; a < seq.size(); ++a) {
        fragile += catalog.objects()[seq[a]].properties.fragile ? 1 : 0;
        for (std::size_t b = a + 1; b < seq.size() && !pair; ++b) {
          pair = properties::must_avoid(catalog.objects()[seq[a]].properties, catalog.objects()[seq[b]].properties);
        }
      }
      with_pair += pair ? 1 : 0;
      with_fragile += fragile >= 3 ? 1 : 0;
    }
    EXPECT_GE(with_pair, 80) << subset;
    EXPECT_GE(with_fragile, 80) << subset;
  }
}

TEST(Decomposition, HacdSplitsAnLShape) {
  const TriangleMesh l = l_prism();
  ASSERT_TRUE(geometry::validate_mesh(l, "l").watertight());
  const DecompositionResult result = decompose(l, "l.obj");
  EXPECT_EQ(result.method, Decomposition::kHacd);
  EXPECT_GE(result.parts.size(), 2u);
  // The parts cover the L and stay close to it (5 cm x 2 cm... = 10 cm^3 solid).
  const auto voxel = geometry::voxelised_mass_properties(result.parts, 64);
  EXPECT_GT(voxel.volume_m3, 0.95 * 10e-6);
  EXPECT_LT(voxel.volume_m3, 1.3 * 10e-6);
}

// A dense scan is decomposed as a simplified copy within the face budget: the parts still cover
// the object and stay close to it, and the catalog records what was done.
TEST(Decomposition, ADenseMeshIsDecomposedWithinTheFaceBudget) {
  const TriangleMesh dense = catalog::shapes::ellipsoid(0.04, 0.03, 0.05, Eigen::Vector3d::Zero(), 60, 80);
  ASSERT_GT(dense.faces.size(), 3 * kDecompositionFaceBudget);
  const DecompositionResult result = decompose(dense, "dense.obj", 8);
  EXPECT_EQ(result.method, Decomposition::kHacd);
  ASSERT_EQ(result.notes.size(), 1u);
  EXPECT_NE(result.notes[0].find("simplified from " + std::to_string(dense.faces.size())), std::string::npos) << result.notes[0];
  const double volume = geometry::surface_mass_properties(dense).volume_m3;
  // Clustering pulls a curved surface inward by up to a cell (a few mm here), and voxel centres at
  // 64 cells undercount thin rims: 10% below the mesh's volume is the measured gap.
  const auto covered = geometry::voxelised_mass_properties(result.parts, 64);
  EXPECT_GT(covered.volume_m3, 0.88 * volume);
  EXPECT_LT(covered.volume_m3, 1.15 * volume);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kHeader = "id,name,category,subset,mesh,soft,sharp,fragile,density_level,medicine,edible,household_chemical,ignition,flammable,outer_material,inner_material\n";

TEST(CatalogFiles, CsvImportDecomposesAndValidates) {
  test::TempDir dir;
  geometry::save_obj(l_prism(), dir / "meshes" / "bracket.obj");
  geometry::save_obj(test::box_mesh({0.05, 0.04, 0.03}), dir / "meshes" / "box.obj");
  test::write_file(dir / "props.csv", std::string(kHeader) +
                                          "bracket,steel bracket,bracket,hardware_stationery,meshes/bracket.obj,0,1,0,5,0,0,0,0,0,steel,steel\n"
                                          "box,box of tea,box,kitchen,meshes/box.obj,0,0,0,1,0,1,0,0,0,cardboard,paper\n");
  const Catalog catalog = import_folder(dir.path(), dir / "props.csv");
  ASSERT_EQ(catalog.size(), 2u);
  EXPECT_EQ(catalog.at("bracket").decomposition, Decomposition::kHacd);
  EXPECT_TRUE(catalog.at("bracket").properties.sharp);
  EXPECT_NEAR(catalog.at("box").mass.volume_m3, 6e-5, 1e-10);  // OBJ text through assimp floats

  // Save and load back as JSON: same objects, parts now provided.
  save_catalog_json(catalog, dir / "out" / "mine.json");
  const Catalog again = load_catalog_file(dir / "out" / "mine.json");
  ASSERT_EQ(again.size(), 2u);
  EXPECT_EQ(again.at("bracket").convex_parts.size(), catalog.at("bracket").convex_parts.size());
  EXPECT_EQ(again.at("bracket").decomposition, Decomposition::kHacd);
  EXPECT_NEAR(again.at("box").mass.volume_m3, 6e-5, 1e-9);
  EXPECT_EQ(again.at("box").properties, catalog.at("box").properties);
}

TEST(CatalogFiles, BadRowsGetErrorsNamingLineFieldAndValue) {
  test::TempDir dir;
  geometry::save_obj(test::box_mesh({0.05, 0.04, 0.03}), dir / "box.obj");
  const std::string good = "box,box,box,kitchen,box.obj,0,0,0,1,0,1,0,0,0,cardboard,paper\n";
  test::write_file(dir / "missing.csv", "id,name,mesh\nbox,box,box.obj\n");
  EXPECT_NE(error_of([&] { import_folder(dir.path(), dir / "missing.csv"); }).find("missing.csv: missing column(s) 'category', 'subset', 'soft'"),
            std::string::npos);
  test::write_file(dir / "level.csv", std::string(kHeader) + good + "b2,box,box,kitchen,box.obj,0,0,0,8,0,1,0,0,0,cardboard,paper\n");
  EXPECT_NE(error_of([&] { import_folder(dir.path(), dir / "level.csv"); }).find("level.csv:3: column 'density_level' value '8' is outside [0, 5]"),
            std::string::npos);
  // Imported objects may name subsets of their own, but not "all" or a name that is not id-like.
  test::write_file(dir / "subset.csv", std::string(kHeader) + "b,box,box,garden,box.obj,0,0,0,1,0,1,0,0,0,cardboard,paper\n");
  EXPECT_EQ(import_folder(dir.path(), dir / "subset.csv").subset_indices("garden").size(), 1u);
  test::write_file(dir / "subset.csv", std::string(kHeader) + "b,box,box,all,box.obj,0,0,0,1,0,1,0,0,0,cardboard,paper\n");
  EXPECT_NE(error_of([&] { import_folder(dir.path(), dir / "subset.csv"); }).find("subset.csv:2: column 'subset': subset 'all' is the union"),
            std::string::npos);
  test::write_file(dir / "subset.csv", std::string(kHeader) + "b,box,box,my garden,box.obj,0,0,0,1,0,1,0,0,0,cardboard,paper\n");
  EXPECT_NE(error_of([&] { import_folder(dir.path(), dir / "subset.csv"); }).find("subset 'my garden' must be 1 to 128 of"), std::string::npos);
  test::write_file(dir / "mesh.csv", std::string(kHeader) + "b,box,box,kitchen,nothere.obj,0,0,0,1,0,1,0,0,0,cardboard,paper\n");
  EXPECT_NE(error_of([&] { import_folder(dir.path(), dir / "mesh.csv"); }).find("nothere.obj: mesh file does not exist"), std::string::npos);
  test::write_file(dir / "material.csv", std::string(kHeader) + "b,box,box,kitchen,box.obj,0,0,0,1,0,1,0,0,0,\"tab\there\",paper\n");
  EXPECT_NE(error_of([&] { import_folder(dir.path(), dir / "material.csv"); }).find("material.csv:2: material name 'tab?here' must be at most 64"),
            std::string::npos);
  test::write_file(dir / "twice.csv", std::string(kHeader) + good + good);
  EXPECT_NE(error_of([&] { import_folder(dir.path(), dir / "twice.csv"); }).find("object id 'box' appears twice"), std::string::npos);
}

// Material names outside the table (open vocabulary) are imported as given and survive a
// round trip through the catalog's JSON file.
TEST(CatalogFiles, UnknownMaterialsRoundTrip) {
  test::TempDir dir;
  geometry::save_obj(test::box_mesh({0.05, 0.04, 0.03}), dir / "box.obj");
  test::write_file(dir / "open.csv", std::string(kHeader) + "can,soda can,can,kitchen,box.obj,0,0,0,2,0,1,0,0,0,aluminium,liquid\n" +
                                         "duck,rubber duck,toy,daily_necessities,box.obj,1,0,0,1,0,0,0,0,0,rubber,kryptonite\n");
  const Catalog imported = import_folder(dir.path(), dir / "open.csv");
  ASSERT_EQ(imported.size(), 2u);
  EXPECT_EQ(imported.objects()[0].properties.outer_material, "aluminium");
  EXPECT_EQ(imported.objects()[0].properties.inner_material, "liquid");
  EXPECT_EQ(imported.objects()[1].properties.inner_material, "kryptonite");
  save_catalog_json(imported, dir / "open.json");
  const Catalog back = load_catalog_json(dir / "open.json");
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(back.objects()[i].properties, imported.objects()[i].properties) << i;
}

TEST(CatalogFiles, JsonErrorsNameThePath) {
  test::TempDir dir;
  test::write_file(dir / "a.json", R"({"format": "opapack-catalog", "objects": [{"id": "x", "name": "x", "category": "c", "subset": "kitchen", "mesh": "m.obj"}]})");
  EXPECT_NE(error_of([&] { load_catalog_file(dir / "a.json"); }).find("a.json: missing field 'objects[0].properties'"), std::string::npos);
  test::write_file(dir / "b.json", R"({"objects": []})");
  EXPECT_NE(error_of([&] { load_catalog_file(dir / "b.json"); }).find("b.json: not an opapack catalog"), std::string::npos);
  test::write_file(dir / "c.yaml", "x");
  EXPECT_NE(error_of([&] { load_catalog_file(dir / "c.yaml"); }).find("unknown catalog format '.yaml'"), std::string::npos);
  // Values of the wrong JSON type are bad input naming the field, never an internal error.
  geometry::save_obj(test::box_mesh({0.05, 0.04, 0.03}), dir / "m.obj");
  const std::string props = R"("properties": {"soft": false, "sharp": false, "fragile": false, "density_level": 2, "medicine": false,
      "edible": false, "household_chemical": false, "ignition": false, "flammable": false, "outer_material": 3})";
  test::write_file(dir / "d.json", R"({"format": "opapack-catalog", "objects": [{"id": "x", "name": "x", "category": "c", "subset": "kitchen",
      "mesh": "m.obj", )" + props + "}]}");
  const auto kind_of = [&](const std::filesystem::path& file) {
    try {
      load_catalog_file(file);
    } catch (const Error& e) {
      return std::pair{e.kind(), std::string(e.what())};
    }
    return std::pair{ErrorKind::kInternal, std::string("accepted")};
  };
  EXPECT_EQ(kind_of(dir / "d.json"), std::pair(ErrorKind::kInput, (dir / "d.json").string() +
                                                                     ": field 'objects[0].properties.outer_material' value 3 is not a material name"));
  test::write_file(dir / "e.json", R"({"format": 3, "objects": []})");
  EXPECT_EQ(kind_of(dir / "e.json").first, ErrorKind::kInput);
  test::write_file(dir / "f.json", R"({"format": "opapack-catalog", "objects": [{"id": "x", "name": "x", "category": "c", "subset": "kitchen",
      "mesh": "m.obj", "parts": ["m.obj"], "decomposition": 7, )" + props.substr(0, props.find(", \"outer")) + "}}]}");
  EXPECT_EQ(kind_of(dir / "f.json").first, ErrorKind::kInput) << kind_of(dir / "f.json").second;
  // A density level past 2^32 is refused as itself, not wrapped into 0..5 (2^32 + 3 read as 3).
  std::string huge_level = R"({"format": "opapack-catalog", "objects": [{"id": "x", "name": "x", "category": "c", "subset": "kitchen",
      "mesh": "m.obj", )" + props + "}]}";
  huge_level.replace(huge_level.find("\"density_level\": 2"), 18, "\"density_level\": 4294967299");
  huge_level.replace(huge_level.find("\"outer_material\": 3"), 19, "\"outer_material\": \"plastic\"");
  test::write_file(dir / "g.json", huge_level);
  EXPECT_EQ(kind_of(dir / "g.json"), std::pair(ErrorKind::kInput, (dir / "g.json").string() +
                                                                     ": field 'objects[0].properties.density_level' value 4294967299 is not an integer in 0..5"));
}

TEST(CatalogFiles, OpenScanFallsBackToVoxelisedParts) {
  test::TempDir dir;
  TriangleMesh open = test::box_mesh({0.05, 0.05, 0.05});
  open.faces.pop_back();
  open.faces.pop_back();  // a missing square: an open scan
  geometry::save_obj(open, dir / "scan.obj");
  test::write_file(dir / "p.csv", std::string(kHeader) + "scan,scanned box,box,kitchen,scan.obj,0,0,0,2,0,0,0,0,0,plastic,air\n");
  const Catalog catalog = import_folder(dir.path(), dir / "p.csv");
  const CatalogObject& o = catalog.at("scan");
  EXPECT_FALSE(o.watertight);
  EXPECT_EQ(o.mass.method, geometry::MassMethod::kVoxelisedParts);
  EXPECT_NEAR(o.mass.volume_m3, 1.25e-4, 0.05 * 1.25e-4);
  ASSERT_FALSE(o.warnings.empty());
  EXPECT_NE(o.warnings[0].find("mesh is open"), std::string::npos);
}

TEST(Ycb, ImportsAllScansWithProvidedParts) {
  const auto dir = test::ycb_dir();
  if (dir.empty()) GTEST_SKIP() << "YCB meshes not found (set OPAPACK_YCB_DIR)";
  const Catalog catalog = import_ycb(dir, default_ycb_properties());
  ASSERT_EQ(catalog.size(), 78u);
  int with_mass = 0;
  for (const auto& o : catalog.objects()) {
    EXPECT_EQ(o.subset, "ycb");
    EXPECT_EQ(o.decomposition, Decomposition::kProvided) << o.id;
    EXPECT_GE(o.convex_parts.size(), 1u);
    EXPECT_FALSE(o.poses.empty()) << o.id;
    EXPECT_GT(o.mass.volume_m3, 0) << o.id;
    with_mass += o.measured_mass_kg ? 1 : 0;
  }
  EXPECT_GT(with_mass, 60);
  // A soup can: about 6.7 cm across and 10 cm tall.
  const auto extent = catalog.at("ycb_005_tomato_soup_can").mesh.bounds().extents();
  EXPECT_NEAR(extent.z(), 0.101, 0.005);
  EXPECT_TRUE(catalog.at("ycb_005_tomato_soup_can").properties.edible);
  EXPECT_TRUE(catalog.at("ycb_048_hammer").properties.sharp);
}

}  // namespace
}  // namespace opapack::catalog

namespace opapack::catalog {
namespace {

TEST(OrientationCache, ReusesWhatItWroteAndIgnoresDamage) {
  test::TempDir dir;
  const Catalog& catalog = builtin();
  const std::vector<std::size_t> indices = {0, 5, 17, 400, 900};
  OrientationCacheStats stats;
  const auto fresh = orientations_for(catalog, indices, 0.01, 2, dir.path(), &stats);
  EXPECT_EQ(stats.computed, indices.size());
  const auto again = orientations_for(catalog, indices, 0.01, 2, dir.path(), &stats);
  EXPECT_EQ(stats.reused, indices.size());
  EXPECT_EQ(stats.computed, 0u);
  ASSERT_EQ(fresh.size(), again.size());
  for (std::size_t k = 0; k < fresh.size(); ++k) {
    ASSERT_EQ(fresh[k].size(), again[k].size());
    for (std::size_t o = 0; o < fresh[k].size(); ++o) {
      EXPECT_EQ(fresh[k][o].maps, again[k][o].maps);
      EXPECT_EQ(fresh[k][o].rotation, again[k][o].rotation);
      EXPECT_EQ(fresh[k][o].translation, again[k][o].translation);
    }
  }
  // Another cell size has its own file; a new object is computed and added.
  orientations_for(catalog, {1}, 0.02, 1, dir.path(), &stats);
  EXPECT_EQ(stats.computed, 1u);
  orientations_for(catalog, {0, 1}, 0.01, 1, dir.path(), &stats);
  EXPECT_EQ(stats.reused, 1u);
  // A damaged file is ignored and rewritten.
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    std::string bytes = test::read_file(entry.path());
    test::write_file(entry.path(), bytes.substr(0, bytes.size() / 2));
  }
  const auto rebuilt = orientations_for(catalog, indices, 0.01, 2, dir.path(), &stats);
  EXPECT_EQ(stats.computed, indices.size());
  EXPECT_EQ(rebuilt[2][0].maps, fresh[2][0].maps);
  // No cache folder: nothing is written.
  orientations_for(catalog, indices, 0.01, 1, {}, &stats);
  EXPECT_EQ(stats.computed, indices.size());
}

// A file that parses but holds values the rasteriser never writes (what fuzz_orientation_cache checks for:
// a pose index the object does not have, a NaN height) is not served; the maps are computed again.
TEST(OrientationCache, ParsedButImplausibleEntriesAreComputedAgain) {
  const Catalog& catalog = builtin();
  const std::vector<std::size_t> one = {5};
  const auto fresh = orientations_for(catalog, one, 0.01, 1, {});
  // The first orientation's fields follow the header (magic, stamp, cell, entry count) and the
  // entry's fingerprint and count: rotation (9 doubles), translation (3), then the pose index.
  const std::string stamp = std::string(version()) + " " + git_commit();
  const std::size_t first = std::string("opapack-orientations-1\n").size() + 4 + stamp.size() + 8 + 8 + 8 + 4;
  const std::size_t pose_at = first + 12 * sizeof(double);
  const std::size_t height_at = pose_at + 4 * sizeof(int) + 2 * sizeof(double);  // pose, yaw, probability, nx, ny, cell
  for (const auto& [offset, bytes] : {std::pair{pose_at, std::string("\xe8\x03\x00\x00", 4)},  // pose 1000
                                      std::pair{height_at, std::string("\x00\x00\xc0\x7f", 4)}}) {  // a NaN height
    test::TempDir dir;
    orientations_for(catalog, one, 0.01, 1, dir.path());
    const auto file = dir / "orientations-10000um.bin";
    std::string content = test::read_file(file);
    ASSERT_GT(content.size(), offset + bytes.size());
    content.replace(offset, bytes.size(), bytes);
    test::write_file(file, content);
    OrientationCacheStats stats;
    const auto served = orientations_for(catalog, one, 0.01, 1, dir.path(), &stats);
    EXPECT_EQ(stats.computed, 1u) << "offset " << offset;
    ASSERT_EQ(served[0].size(), fresh[0].size());
    EXPECT_EQ(served[0][0].pose, fresh[0][0].pose);
    EXPECT_EQ(served[0][0].maps, fresh[0][0].maps);
  }
}

TEST(OrientationCache, FingerprintFollowsTheGeometry) {
  CatalogObject a = builtin().objects()[3];
  const auto before = orientation_fingerprint(a);
  EXPECT_EQ(before, orientation_fingerprint(builtin().objects()[3]));
  a.convex_parts[0].vertices[0].x() += 1e-6;
  a.watertight = false;  // so the parts are the solid surfaces hashed
  EXPECT_NE(before, orientation_fingerprint(a));
}

}  // namespace
}  // namespace opapack::catalog
