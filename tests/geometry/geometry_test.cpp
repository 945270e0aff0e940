#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <tuple>
#include <cstring>
#include <numbers>

#include "opapack/catalog/shapes.hpp"
#include "opapack/core/error.hpp"
#include "opapack/core/rng.hpp"
#include "opapack/geometry/distance.hpp"
#include "opapack/geometry/hull.hpp"
#include "opapack/geometry/mass.hpp"
#include "opapack/geometry/mesh_io.hpp"
#include "opapack/geometry/orientations.hpp"
#include "opapack/geometry/raster.hpp"
#include "opapack/geometry/sampling.hpp"
#include "opapack/geometry/self_intersection.hpp"
#include "opapack/geometry/stable_poses.hpp"
#include "opapack/geometry/validation.hpp"
#include "test_support.hpp"

namespace opapack::geometry {
namespace {

using Eigen::Vector3d;
namespace shapes = catalog::shapes;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    return e.what();
  }
  return "";
}

TEST(Mass, BoxVolumeAndCentre) {
  const TriangleMesh box = test::box_mesh({0.02, 0.04, 0.06}, {0.01, 0, 0});
  const MassProperties m = surface_mass_properties(box);
  EXPECT_NEAR(m.volume_m3, 0.02 * 0.04 * 0.06, 1e-12);
  EXPECT_TRUE(m.center_of_mass_m.isApprox(Vector3d(0.02, 0.02, 0.03), 1e-9));
  EXPECT_TRUE(validate_mesh(box, "box").watertight());
}

TEST(Mass, VoxelFallbackMatchesTheSolid) {
  // Two touching boxes forming an L: 3x1x1 + 1x1x2 (cm) = 5 cm^3.
  const std::vector<TriangleMesh> parts = {test::box_mesh({0.03, 0.01, 0.01}), test::box_mesh({0.01, 0.01, 0.02}, {0, 0, 0.01})};
  const MassProperties m = voxelised_mass_properties(parts, 96);
  EXPECT_NEAR(m.volume_m3, 5e-6, 0.03 * 5e-6);
  // Centre: (3*1.5 + 2*0.5)/5 = 1.1 cm in x, 0.5 in y, (3*0.5 + 2*2)/5 = 1.1 in z.
  EXPECT_TRUE(m.center_of_mass_m.isApprox(Vector3d(0.011, 0.005, 0.011), 2e-2)) << m.center_of_mass_m.transpose();
  EXPECT_EQ(m.method, MassMethod::kVoxelisedParts);
}

TEST(Validation, OpenMeshIsAcceptedWithAWarning) {
  TriangleMesh box = test::box_mesh({0.05, 0.05, 0.05});
  box.faces.pop_back();
  const MeshReport r = validate_mesh(box, "scan.obj");
  EXPECT_FALSE(r.watertight());
  EXPECT_GT(r.open_edges, 0u);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("scan.obj: mesh is open"), std::string::npos);
}

TEST(Validation, CrossingTrianglesAreASelfIntersection) {
  TriangleMesh overlapping = test::box_mesh({0.04, 0.04, 0.04});
  overlapping.append(test::box_mesh({0.04, 0.04, 0.04}, {0.02, 0.01, 0.01}));
  const MeshReport r = validate_mesh(overlapping, "scan.ply");
  EXPECT_GT(r.self_intersections, 0u);
  EXPECT_FALSE(r.watertight());
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.back().find("scan.ply: mesh self-intersects"), std::string::npos);
  // Touching face to face, along an edge, or not at all is no intersection.
  for (const Vector3d& offset : {Vector3d(0.04, 0, 0), Vector3d(0.04, 0.04, 0), Vector3d(0.1, 0, 0), Vector3d(0.04, 0.013, 0.007)}) {
    TriangleMesh touching = test::box_mesh({0.04, 0.04, 0.04});
    touching.append(test::box_mesh({0.04, 0.04, 0.04}, offset));
    EXPECT_EQ(count_self_intersections(touching), 0u) << offset.transpose();
  }
  EXPECT_EQ(count_self_intersections(shapes::cylinder(0.03, 0.1)), 0u);
}

TEST(Validation, FindsTheKnownScanArtefactsInYcb) {
  const auto dir = test::ycb_dir();
  if (dir.empty()) GTEST_SKIP() << "YCB meshes not found";
  // The dataset documents 4 crossing triangle pairs in the wrench and 1 in the racquetball.
  EXPECT_EQ(count_self_intersections(load_mesh(dir / "042_adjustable_wrench" / "mesh.obj")), 4u);
  EXPECT_EQ(count_self_intersections(load_mesh(dir / "057_racquetball" / "mesh.obj")), 1u);
  EXPECT_EQ(count_self_intersections(load_mesh(dir / "025_mug" / "mesh.obj")), 0u);
}

TEST(Validation, FatalProblemsNameTheSource) {
  TriangleMesh empty;
  EXPECT_EQ(error_of([&] { validate_mesh(empty, "a.obj"); }), "a.obj: mesh has no faces");
  TriangleMesh nan_mesh = test::box_mesh({0.05, 0.05, 0.05});
  nan_mesh.vertices[3].y() = std::nan("");
  EXPECT_EQ(error_of([&] { validate_mesh(nan_mesh, "b.obj"); }), "b.obj: vertex 3 has a non-finite coordinate (0, nan, 0)");
  TriangleMesh flat;
  flat.vertices = {Vector3d(0, 0, 0), Vector3d(0.1, 0, 0), Vector3d(0.2, 0, 0)};
  flat.faces = {{0, 1, 2}, {2, 1, 0}};
  EXPECT_EQ(error_of([&] { validate_mesh(flat, "c.obj"); }), "c.obj: all 2 faces are degenerate (zero area)");
  const TriangleMesh huge = test::box_mesh({30, 1, 1});
  EXPECT_NE(error_of([&] { validate_mesh(huge, "d.obj"); }).find("d.obj: absurd size: largest extent 30 m exceeds 2 m"), std::string::npos);
  TriangleMesh bad_index = test::box_mesh({0.05, 0.05, 0.05});
  bad_index.faces[0][1] = 99;
  EXPECT_EQ(error_of([&] { validate_mesh(bad_index, "e.obj"); }), "e.obj: face 0 references vertex 99 but the mesh has 8");
}

// Every supported format of the same tetrahedron loads to the same mesh.
std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto byte = [&](std::size_t k) { return static_cast<unsigned>(static_cast<unsigned char>(bytes[k])); };
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (byte(i) << 16) | (byte(i + 1) << 8) | byte(i + 2);
    out += {table[v >> 18], table[(v >> 12) & 63], table[(v >> 6) & 63], table[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = byte(i) << 16;
    out += {table[v >> 18], table[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (byte(i) << 16) | (byte(i + 1) << 8);
    out += {table[v >> 18], table[(v >> 12) & 63], table[(v >> 6) & 63], '='};
  }
  return out;
}

TEST(MeshIo, ReadsObjStlPlyGltfAndGlb) {
  test::TempDir dir;
  const float p[4][3] = {{0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}, {0, 0, 0.1f}};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string obj, stl = "solid t\n", ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : p) {
    obj += "v " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
    ply += std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
  }
  for (const auto& t : f) {
    obj += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
    ply += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
    stl += "facet normal 0 0 0\nouter loop\n";
    for (int k : t) stl += "vertex " + std::to_string(p[k][0]) + " " + std::to_string(p[k][1]) + " " + std::to_string(p[k][2]) + "\n";
    stl += "endloop\nendfacet\n";
  }
  stl += "endsolid t\n";
  std::string buffer(sizeof p + sizeof(unsigned short) * 12, '\0');
  std::memcpy(buffer.data(), p, sizeof p);
  unsigned short indices[12];
  for (int t = 0; t < 4; ++t) {
    for (int k = 0; k < 3; ++k) indices[t * 3 + k] = static_cast<unsigned short>(f[t][k]);
  }
  std::memcpy(buffer.data() + sizeof p, indices, sizeof indices);
  const std::string gltf = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
    "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
    "buffers":[{"byteLength":72,"uri":"data:application/octet-stream;base64,)" + base64(buffer) + R"("}],
    "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":24}],
    "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[0.1,0.1,0.1]},
                 {"bufferView":1,"componentType":5123,"count":12,"type":"SCALAR"}]})";
  // The same scene as binary glTF: a 12-byte header, a JSON chunk and a BIN chunk.
  std::string glb_json = gltf;
  glb_json.replace(glb_json.find("\"uri\""), std::string("\"uri\":\"data:application/octet-stream;base64,").size() + base64(buffer).size() + 1, "\"x\":0");
  while (glb_json.size() % 4 != 0) glb_json += ' ';
  std::string bin = buffer;
  while (bin.size() % 4 != 0) bin += '\0';
  auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const std::string glb = "glTF" + u32(2) + u32(static_cast<std::uint32_t>(12 + 8 + glb_json.size() + 8 + bin.size())) +
                          u32(static_cast<std::uint32_t>(glb_json.size())) + "JSON" + glb_json +
                          u32(static_cast<std::uint32_t>(bin.size())) + std::string("BIN\0", 4) + bin;
  test::write_file(dir / "t.glb", glb);
  test::write_file(dir / "t.obj", obj);
  test::write_file(dir / "t.stl", stl);
  test::write_file(dir / "t.ply", ply);
  test::write_file(dir / "t.gltf", gltf);
  for (const char* name : {"t.obj", "t.stl", "t.ply", "t.gltf", "t.glb"}) {
    const TriangleMesh mesh = load_mesh(dir / name);
    EXPECT_EQ(mesh.vertices.size(), 4u) << name;
    EXPECT_EQ(mesh.faces.size(), 4u) << name;
    const MeshReport report = validate_mesh(mesh, name);
    EXPECT_TRUE(report.watertight()) << name;
    EXPECT_NEAR(surface_mass_properties(mesh).volume_m3, 0.001 / 6, 1e-9) << name;
  }
  // Round trips through our own writers.
  save_obj(load_mesh(dir / "t.stl"), dir / "back.obj");
  EXPECT_EQ(load_mesh(dir / "back.obj").faces.size(), 4u);
}

// Vertex clustering: the budget holds for any budget, the result stays inside the mesh's bounds
// (each vertex is a mean of original ones), and it stays a closed outward surface of about the
// same volume.
RC_GTEST_PROP(Simplify, FitsTheBudgetAndStaysCloseToTheMesh, (std::uint16_t budget_seed)) {
  const std::size_t budget = 200 + budget_seed % 1500;
  const TriangleMesh dense = shapes::ellipsoid(0.05, 0.02, 0.03, Eigen::Vector3d::Zero(), 40, 60);
  const TriangleMesh s = simplified(dense, budget);
  RC_ASSERT(s.faces.size() <= budget);
  RC_ASSERT(s.faces.size() >= 4u);
  const Aabb box = dense.bounds(), out = s.bounds();
  RC_ASSERT((out.min.array() >= box.min.array() - 1e-12).all());
  RC_ASSERT((out.max.array() <= box.max.array() + 1e-12).all());
  // Still closed and outward: a volume near the original's.
  const double volume = surface_mass_properties(dense).volume_m3, kept = surface_mass_properties(s).volume_m3;
  RC_ASSERT(kept > 0.8 * volume);
  RC_ASSERT(kept < 1.05 * volume);
}

TEST(Simplify, AMeshWithinTheBudgetIsReturnedAsItIs) {
  const TriangleMesh box = shapes::box(0.1, 0.1, 0.1);
  const TriangleMesh s = simplified(box, 12);
  EXPECT_EQ(s.vertices, box.vertices);
  EXPECT_EQ(s.faces, box.faces);
}

TEST(MeshIo, BadFilesGetOneLineErrors) {
  test::TempDir dir;
  // Found by fuzzing: assimp reads a PLY whose header never ends forever.
  test::write_file(dir / "open.ply",
                   "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_NE(error_of([&] { load_mesh(dir / "open.ply"); }).find("open.ply: PLY header line 7 starts with the unknown keyword '0'"), std::string::npos);
  // Also found by fuzzing: faces cut short made assimp's triangulation abort the process.
  test::write_file(dir / "cut.ply",
                   "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\n"
                   "property list uchar int vertex_indices\nend_header\n0 0 0\n0.1 0 0\n0 0.1 0\n0 0 0.tex 4\nproperty float x\nprope1 2 3\n");
  EXPECT_NE(error_of([&] { load_mesh(dir / "cut.ply"); }).find("cut.ply: "), std::string::npos);
  // Also found by fuzzing: an end_header followed by a control byte made assimp loop forever.
  const std::string header_tail = "element face 4\nproperty list uchar int vertex_indices\nend_header";
  test::write_file(dir / "glued.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                      "property float z\n" + header_tail + "\x02" + "0 0 0\n0.1 0 0\n0 0.1 0\n0 0 0.1\n3 0 2 1\n");
  EXPECT_NE(error_of([&] { load_mesh(dir / "glued.ply"); }).find("glued.ply: PLY header line 9 holds the control or non-ASCII byte 0x02"),
            std::string::npos);
  test::write_file(dir / "typo.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproprety float x\nend_header\n");
  EXPECT_NE(error_of([&] { load_mesh(dir / "typo.ply"); }).find("typo.ply: PLY header line 4 starts with the unknown keyword 'proprety'"),
            std::string::npos);
  test::write_file(dir / "fake.ply", "solid x\n");
  EXPECT_NE(error_of([&] { load_mesh(dir / "fake.ply"); }).find("not a PLY file"), std::string::npos);
  EXPECT_EQ(error_of([&] { load_mesh(dir / "missing.obj"); }), (dir / "missing.obj").string() + ": mesh file does not exist");
  test::write_file(dir / "x.fbx", "junk");
  EXPECT_NE(error_of([&] { load_mesh(dir / "x.fbx"); }).find("unsupported mesh format '.fbx'"), std::string::npos);
  test::write_file(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_NE(error_of([&] { load_mesh(dir / "points.obj"); }).find("points.obj: "), std::string::npos);
  test::write_file(dir / "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  EXPECT_NE(error_of([&] { load_mesh(dir / "nan.obj"); }).find("has a non-finite coordinate (nan"), std::string::npos);
  test::write_file(dir / "garbage.stl", "solid x\nthis is not stl\n");
  EXPECT_NE(error_of([&] { load_mesh(dir / "garbage.stl"); }).find("garbage.stl: "), std::string::npos);
}

TEST(Hull, CubeHasSixSquareFacets) {
  const ConvexHull hull = convex_hull(test::box_mesh({0.1, 0.1, 0.1}).vertices, "cube");
  EXPECT_EQ(hull.facets.size(), 6u);
  for (const auto& f : hull.facets) EXPECT_EQ(f.polygon.size(), 4u);
  EXPECT_NEAR(hull.volume_m3(), 0.001, 1e-12);
  EXPECT_NE(error_of([] { convex_hull({Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(1, 1, 0)}, "flat"); })
                .find("flat: points span no volume"),
            std::string::npos);
}

TEST(StablePoses, BoxRestsOnItsLargestFacesFirst) {
  const TriangleMesh box = test::box_mesh({0.01, 0.02, 0.03});
  const auto poses = stable_poses(convex_hull(box.vertices, "box"), surface_mass_properties(box).center_of_mass_m);
  ASSERT_EQ(poses.size(), 4u);
  double total = 0;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const Aabb b = box.transformed(Eigen::Isometry3d(poses[k].rotation)).bounds();
    // The two most probable rest on the 2 x 3 faces (height 1 cm), then the 1 x 3 faces.
    EXPECT_NEAR(b.extents().z(), k < 2 ? 0.01 : 0.02, 1e-9) << k;
    // Axis-aligned footprint after the minimum-rectangle yaw.
    EXPECT_NEAR(b.extents().x() * b.extents().y(), k < 2 ? 6e-4 : 3e-4, 1e-9) << k;
    total += poses[k].probability;
    if (k > 0) {
      EXPECT_LE(poses[k].probability, poses[k - 1].probability);
    }
  }
  EXPECT_LT(total, 1.0);
}

TEST(StablePoses, TallCylinderLiesOnItsSideThenStandsOnItsCaps) {
  const TriangleMesh cylinder = shapes::cylinder(0.02, 0.1, 0, 24);
  const auto poses = stable_poses(convex_hull(cylinder.vertices, "cyl"), surface_mass_properties(cylinder).center_of_mass_m);
  // The 24 side strips (15 degrees apart) are one resting pose; the caps are two more.
  ASSERT_EQ(poses.size(), 3u);
  auto height = [&](std::size_t k) { return cylinder.transformed(Eigen::Isometry3d(poses[k].rotation)).bounds().extents().z(); };
  EXPECT_NEAR(height(0), 0.04, 2e-3);
  EXPECT_NEAR(height(1), 0.1, 1e-9);
  EXPECT_NEAR(height(2), 0.1, 1e-9);
  // Cap solid angle seen from the centre: 2 pi (1 - cos(atan(r / (h/2)))) / 4 pi.
  const double cap = 0.5 * (1 - std::cos(std::atan(0.02 / 0.05)));
  EXPECT_NEAR(poses[1].probability, cap, 0.005);
  EXPECT_NEAR(poses[0].probability, 1 - 2 * cap, 0.01);
}

TEST(StablePoses, SquatCylinderStandsFirst) {
  const TriangleMesh can = shapes::cylinder(0.05, 0.02, 0, 32);
  const auto poses = stable_poses(convex_hull(can.vertices, "can"), surface_mass_properties(can).center_of_mass_m);
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_NEAR(can.transformed(Eigen::Isometry3d(poses[0].rotation)).bounds().extents().z(), 0.02, 1e-9);
  EXPECT_GT(poses[0].probability, poses[2].probability);
}

TEST(StablePoses, FaceWithTheCentreOfMassOutsideIsNotStable) {
  // A sheared block: its bottom face spans x in [0, 1] cm but the centre of mass is at x = 2 cm.
  std::vector<Vector3d> points;
  for (double y : {0.0, 0.01}) {
    for (double x : {0.0, 0.01}) points.emplace_back(x, y, 0.0);
    for (double x : {0.03, 0.04}) points.emplace_back(x, y, 0.01);
  }
  const ConvexHull hull = convex_hull(points, "sheared");
  const auto poses = stable_poses(hull, Vector3d(0.02, 0.005, 0.005), 10);
  ASSERT_FALSE(poses.empty());
  for (const auto& p : poses) {
    EXPECT_GT(hull.facets[static_cast<std::size_t>(p.facet)].normal.z(), -0.99) << "rests on the unstable bottom";
  }
}

TEST(Raster, LShapeConservativeMaps) {
  // L: base 3 x 1 x 1 cm, and a 1 x 1 x 2 cm post on its first cell, at 1 cm cells.
  const TriangleMesh base = test::box_mesh({0.03, 0.01, 0.01});
  const TriangleMesh post = test::box_mesh({0.01, 0.01, 0.02}, {0, 0, 0.01});
  const HeightMaps maps = rasterize({&base, &post}, 0.01);
  ASSERT_EQ(maps.nx, 3);
  ASSERT_EQ(maps.ny, 1);
  EXPECT_NEAR(maps.height_m, 0.03, 1e-6);
  const float expected_top[3] = {0.03f, 0.01f, 0.01f};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(maps.bottom[maps.index(i, 0)], 0.0, 1e-6);
    EXPECT_NEAR(maps.top[maps.index(i, 0)], expected_top[i], 1e-6);
    EXPECT_GE(maps.top[maps.index(i, 0)], expected_top[i]);  // rounded outward
  }
  // At 2 cm cells the second cell holds the base's tail only; the first covers the post.
  const HeightMaps coarse = rasterize({&base, &post}, 0.02);
  ASSERT_EQ(coarse.nx, 2);
  EXPECT_NEAR(coarse.top[coarse.index(0, 0)], 0.03, 1e-6);
  EXPECT_NEAR(coarse.top[coarse.index(1, 0)], 0.01, 1e-6);
}

TEST(Raster, UpsideDownLHasRaisedBottoms) {
  // A bridge: two legs 1 x 1 x 2 cm with a 3 x 1 x 1 cm top: the middle cell's bottom is 2 cm up.
  const TriangleMesh leg1 = test::box_mesh({0.01, 0.01, 0.02});
  const TriangleMesh leg2 = test::box_mesh({0.01, 0.01, 0.02}, {0.02, 0, 0});
  const TriangleMesh deck = test::box_mesh({0.03, 0.01, 0.01}, {0, 0, 0.02});
  const HeightMaps maps = rasterize({&leg1, &leg2, &deck}, 0.01);
  EXPECT_NEAR(maps.bottom[maps.index(1, 0)], 0.02, 1e-6);
  EXPECT_NEAR(maps.bottom[maps.index(0, 0)], 0.0, 1e-6);
  EXPECT_NEAR(maps.top[maps.index(1, 0)], 0.03, 1e-6);
}

// Random convex solids: every surface point lies within its cell's [bottom, top].
RC_GTEST_PROP(Raster, MapsCoverEverySurfacePoint, (std::uint64_t seed)) {
  Rng rng(seed);
  std::vector<Vector3d> cloud;
  for (int k = 0; k < 20; ++k) cloud.emplace_back(rng.uniform(0, 0.08), rng.uniform(0, 0.05), rng.uniform(0, 0.06));
  TriangleMesh mesh = convex_hull(cloud, "random").mesh;
  const Aabb box = mesh.bounds();
  mesh = mesh.transformed(Eigen::Isometry3d(Eigen::Translation3d(-box.min)));
  const double cell = rng.uniform(0.004, 0.02);
  const HeightMaps maps = rasterize({&mesh}, cell);
  for (const auto& p : sample_surface({&mesh}, 2000, rng)) {
    const int i = std::min(maps.nx - 1, static_cast<int>(p.x() / cell));
    const int j = std::min(maps.ny - 1, static_cast<int>(p.y() / cell));
    RC_ASSERT(maps.covers(i, j));
    RC_ASSERT(maps.bottom[maps.index(i, j)] <= p.z() + 1e-7);
    RC_ASSERT(maps.top[maps.index(i, j)] >= p.z() - 1e-7);
  }
}

TEST(Orientations, CubeMergesToTwoDistinctYaws) {
  const TriangleMesh cube = test::box_mesh({0.04, 0.04, 0.04});
  const auto poses = stable_poses(convex_hull(cube.vertices, "cube"), surface_mass_properties(cube).center_of_mass_m);
  const auto orientations = build_orientations(poses, {&cube}, 0.01);
  // Every face and every multiple of 90 degrees gives the same maps; 45 degrees differs.
  ASSERT_EQ(orientations.size(), 2u);
  EXPECT_EQ(orientations[0].maps.nx, 4);
  EXPECT_EQ(orientations[1].yaw, 1);
  EXPECT_EQ(orientations[1].maps.nx, 6);  // 4 cm * sqrt(2) = 5.66 cm
  for (const auto& o : orientations) {
    const Aabb b = cube.transformed(o.transform()).bounds();
    EXPECT_NEAR(b.min.norm(), 0.0, 1e-12);
  }
}

TEST(Distance, SeparatedBoxes) {
  const TriangleMesh box = test::box_mesh({0.02, 0.02, 0.02});
  const ConvexShape shape(convex_hull(box.vertices, "box"));
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = Eigen::Isometry3d::Identity();
  b.translation() = Vector3d(0.05, 0, 0);
  EXPECT_NEAR(convex_distance(shape, a, shape, b), 0.03, 1e-6);
  b.translation() = Vector3d(0.02, 0.0, 0.0);
  EXPECT_NEAR(convex_distance(shape, a, shape, b), 0.0, 1e-9);
  b.translation() = Vector3d(0.01, 0.01, 0.0);
  EXPECT_EQ(convex_distance(shape, a, shape, b), 0.0);  // overlapping
}

// FCL's distance against brute force over dense surface samples of random convex solids.
TEST(Distance, MatchesBruteForceOnSampledPoints) {
  Rng rng(11);
  for (int trial = 0; trial < 12; ++trial) {
    std::vector<Vector3d> ca, cb;
    for (int k = 0; k < 12; ++k) ca.emplace_back(rng.uniform(0, 0.05), rng.uniform(0, 0.05), rng.uniform(0, 0.05));
    for (int k = 0; k < 12; ++k) cb.emplace_back(rng.uniform(0, 0.05), rng.uniform(0, 0.05), rng.uniform(0, 0.05));
    const ConvexHull ha = convex_hull(ca, "a"), hb = convex_hull(cb, "b");
    Eigen::Isometry3d pa = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d pb(Eigen::AngleAxisd(rng.uniform(0, 3), Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), 1).normalized()));
    pb.translation() = Vector3d(0.05 + rng.uniform(0, 0.03), rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02));
    const double d = convex_distance(ConvexShape(ha), pa, ConvexShape(hb), pb);
    const auto sa = sample_surface({&ha.mesh}, 3000, rng);
    auto sb = sample_surface({&hb.mesh}, 3000, rng);
    for (auto& p : sb) p = pb * p;
    double brute = std::numeric_limits<double>::infinity();
    for (const auto& p : sa) {
      for (const auto& q : sb) brute = std::min(brute, (p - q).squaredNorm());
    }
    brute = std::sqrt(brute);
    EXPECT_GE(brute, d - 1e-6) << trial;      // samples lie on the surfaces: never closer
    EXPECT_LE(brute, d + 0.004) << trial;     // and dense enough to come within 4 mm
  }
}

}  // namespace
}  // namespace opapack::geometry

namespace opapack::geometry {
namespace {

TEST(MeshIo, BytesInMemoryReadAsTheFileDoes) {
  test::TempDir dir;
  const TriangleMesh box = test::box_mesh({0.03, 0.02, 0.01});
  save_obj(box, dir / "box.obj");
  const TriangleMesh from_file = load_mesh(dir / "box.obj");
  const TriangleMesh from_memory = load_mesh_from_memory(to_obj_text(box), "obj", "request");
  EXPECT_EQ(from_memory.vertices.size(), from_file.vertices.size());
  EXPECT_EQ(from_memory.faces, from_file.faces);
  for (std::size_t i = 0; i < from_file.vertices.size(); ++i) EXPECT_TRUE(from_memory.vertices[i].isApprox(from_file.vertices[i]));
  for (const auto& [bytes, format, message] : {std::tuple{std::string("v 0 0 0\n"), std::string("fbx"), std::string("unsupported mesh format 'fbx'")},
                                               std::tuple{std::string(), std::string("obj"), std::string("mesh is empty")},
                                               std::tuple{std::string("ply\nformat ascii 1.0\nelement vertex 3\x02"), std::string("ply"), std::string("PLY header")}}) {
    try {
      load_mesh_from_memory(bytes, format, "request");
      ADD_FAILURE() << "no error for " << message;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInput);
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("request"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace opapack::geometry
