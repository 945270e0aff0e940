// glTF export (read back and checked with tinygltf's reader) and offscreen PNG rendering.
#include <gtest/gtest.h>

#include <tiny_gltf.h>

#include <opencv2/imgcodecs.hpp>

#include "knife_and_towel.hpp"
#include "opapack/catalog/shapes.hpp"
#include "opapack/core/error.hpp"
#include "opapack/geometry/mass.hpp"
#include "opapack/geometry/mesh_io.hpp"
#include "opapack/viz/gltf.hpp"
#include "opapack/viz/render.hpp"

namespace opapack::viz {
namespace {

TEST(Gltf, GlbHoldsOneNodePerObjectWithItsPoseAndProperties) {
  KnifeAndTowel s;
  const PackedScene scene = packed_scene(*s.model, s.episode(), {});
  test::TempDir dir;
  write_glb(scene, "hm", {{"compactness", 0.1}}, dir / "scene.glb");

  tinygltf::TinyGLTF reader;
  tinygltf::Model gltf;
  std::string error, warning;
  ASSERT_TRUE(reader.LoadBinaryFromFile(&gltf, &error, &warning, (dir / "scene.glb").string())) << error;
  EXPECT_EQ(error, "");
  EXPECT_EQ(warning, "");
  EXPECT_EQ(gltf.asset.version, "2.0");
  ASSERT_EQ(gltf.scenes.size(), 1u);
  EXPECT_EQ(gltf.scenes[0].extras.Get("format").Get<std::string>(), "opapack-scene");
  EXPECT_EQ(gltf.scenes[0].extras.Get("method").Get<std::string>(), "hm");
  ASSERT_EQ(gltf.scenes[0].nodes.size(), 1u);
  const tinygltf::Node& root = gltf.nodes[static_cast<std::size_t>(gltf.scenes[0].nodes[0])];
  EXPECT_EQ(root.name, "container");
  ASSERT_EQ(root.rotation.size(), 4u);
  EXPECT_NEAR(root.rotation[0], -std::sqrt(0.5), 1e-12);  // z-up -> y-up
  ASSERT_EQ(root.children.size(), 1u + scene.objects.size());
  EXPECT_EQ(gltf.nodes[static_cast<std::size_t>(root.children[0])].name, "container_edges");
  EXPECT_EQ(gltf.meshes.size(), 1u + 2u);  // the edges and one per distinct catalog object

  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const tinygltf::Node& node = gltf.nodes[static_cast<std::size_t>(root.children[i + 1])];
    const SceneObject& o = scene.objects[i];
    EXPECT_EQ(node.name, std::to_string(i) + "_" + o.id);
    EXPECT_EQ(node.extras.Get("id").Get<std::string>(), o.id);
    EXPECT_EQ(node.extras.Get("placement").Get<int>(), static_cast<int>(i));
    EXPECT_NEAR(node.extras.Get("load_kg").GetNumberAsDouble(), o.load_kg, 1e-12);
    ASSERT_EQ(node.extras.Get("properties").ArrayLen(), 1u);
    EXPECT_EQ(node.extras.Get("properties").Get(0).Get<std::string>(), o.properties[0]);
    ASSERT_EQ(node.matrix.size(), 16u);
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(node.matrix[static_cast<std::size_t>(12 + d)], o.final_pose().translation()[d], 1e-12);

    const tinygltf::Primitive& primitive = gltf.meshes[static_cast<std::size_t>(node.mesh)].primitives.at(0);
    EXPECT_EQ(primitive.mode, TINYGLTF_MODE_TRIANGLES);
    const auto& mesh = *scene.meshes[o.mesh];
    const tinygltf::Accessor& positions = gltf.accessors[static_cast<std::size_t>(primitive.attributes.at("POSITION"))];
    EXPECT_EQ(positions.count, mesh.vertices.size());
    ASSERT_EQ(positions.minValues.size(), 3u);  // required for POSITION
    EXPECT_NEAR(positions.minValues[2], mesh.bounds().min.z(), 1e-6);
    const tinygltf::Accessor& indices = gltf.accessors[static_cast<std::size_t>(primitive.indices)];
    EXPECT_EQ(indices.count, mesh.faces.size() * 3);
    EXPECT_EQ(indices.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
    const auto& colour = gltf.materials[static_cast<std::size_t>(primitive.material)].pbrMetallicRoughness.baseColorFactor;
    const unsigned expected = property_colour(o.properties);
    EXPECT_NEAR(colour[0], ((expected >> 16) & 255u) / 255.0, 1e-9);
  }
  // The towel lies on the knife: each lists the other as too close.
  const auto& knife = gltf.nodes[static_cast<std::size_t>(root.children[1])];
  ASSERT_EQ(knife.extras.Get("close_to").ArrayLen(), 1u);
  EXPECT_EQ(knife.extras.Get("close_to").Get(0).Get<int>(), 1);
}

// Several boxes stand side by side: each box's objects shifted by its offset along x, its
// pairs renumbered, its container edges in the glTF and its objects in the rendering.
TEST(Scene, SeveralBoxesStandSideBySide) {
  KnifeAndTowel s;
  const PackedScene one = packed_scene(*s.model, s.episode(), {});
  const PackedScene two = packed_scene(*s.model, std::vector<packing::EpisodeResult>{s.episode(), s.episode()}, {});
  ASSERT_EQ(two.box_offsets_x_m.size(), 2u);
  EXPECT_DOUBLE_EQ(two.box_offsets_x_m[1], 0.12);  // a fifth of the 10 cm width apart
  EXPECT_DOUBLE_EQ(two.width_m(), 0.22);
  ASSERT_EQ(two.objects.size(), 2 * one.objects.size());
  EXPECT_EQ(two.meshes.size(), one.meshes.size());  // shared between the boxes
  for (std::size_t i = 0; i < one.objects.size(); ++i) {
    const auto& shifted = two.objects[one.objects.size() + i];
    EXPECT_NEAR(shifted.final_pose().translation().x(), one.objects[i].final_pose().translation().x() + 0.12, 1e-12);
    EXPECT_EQ(shifted.mesh, one.objects[i].mesh);
  }
  ASSERT_EQ(two.close_avoidance_pairs.size(), 2 * one.close_avoidance_pairs.size());
  EXPECT_EQ(two.close_avoidance_pairs.back().a, one.objects.size() + one.close_avoidance_pairs.back().a);
  test::TempDir dir;
  write_glb(two, "hm", {}, dir / "two.glb");
  tinygltf::TinyGLTF reader;
  tinygltf::Model gltf;
  std::string error, warning;
  ASSERT_TRUE(reader.LoadBinaryFromFile(&gltf, &error, &warning, (dir / "two.glb").string())) << error;
  const auto& edges = gltf.meshes[0].primitives[0];
  EXPECT_EQ(gltf.accessors[static_cast<std::size_t>(edges.indices)].count, 2u * 24u);  // 12 edges per box
  write_png(two, dir / "two.png");
  const cv::Mat image = cv::imread((dir / "two.png").string());
  ASSERT_FALSE(image.empty());
}

TEST(Gltf, OneMeshRoundTripsInItsOwnFrame) {
  test::TempDir dir;
  const geometry::TriangleMesh cylinder = catalog::shapes::cylinder(0.03, 0.1);
  write_mesh_glb(cylinder, dir / "can.glb", "can");
  const geometry::TriangleMesh reloaded = geometry::load_mesh(dir / "can.glb");
  EXPECT_EQ(reloaded.faces.size(), cylinder.faces.size());
  EXPECT_NEAR(geometry::surface_mass_properties(reloaded).volume_m3, geometry::surface_mass_properties(cylinder).volume_m3, 1e-9);
  EXPECT_NEAR((reloaded.bounds().max - cylinder.bounds().max).norm(), 0.0, 1e-6);  // not rotated to y-up
  tinygltf::Model model;
  tinygltf::TinyGLTF reader;
  std::string error, warning;
  ASSERT_TRUE(reader.LoadBinaryFromFile(&model, &error, &warning, (dir / "can.glb").string())) << error;
  ASSERT_EQ(model.nodes.size(), 1u);
  EXPECT_EQ(model.nodes[0].name, "can");
  EXPECT_EQ(model.meshes.at(0).name, "can");
  write_mesh_glb(cylinder, dir / "new" / "folder" / "can.glb", "can");  // folders are created, as for every output
  EXPECT_EQ(geometry::load_mesh(dir / "new" / "folder" / "can.glb").faces.size(), cylinder.faces.size());
}

TEST(Gltf, UnwritablePathIsAnOutputErrorNamingIt) {
  KnifeAndTowel s;
  test::TempDir dir;
  test::write_file(dir / "file", "x");  // a folder cannot be created under a file, even as root
  const auto path = dir / "file" / "scene.glb";
  try {
    write_glb(packed_scene(*s.model, s.episode(), {}), "hm", {}, path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kOutput);
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos);
  }
}

// Share of pixels close to an RGB colour.
double share_near(const std::vector<std::uint8_t>& rgb, unsigned colour, int tolerance) {
  const int r = static_cast<int>((colour >> 16) & 255u), g = static_cast<int>((colour >> 8) & 255u), b = static_cast<int>(colour & 255u);
  std::size_t hits = 0;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    if (std::abs(rgb[i] - r) <= tolerance && std::abs(rgb[i + 1] - g) <= tolerance && std::abs(rgb[i + 2] - b) <= tolerance) ++hits;
  }
  return static_cast<double>(hits) / static_cast<double>(rgb.size() / 3);
}

TEST(Render, OffscreenImageShowsTheObjectsInTheirColours) {
  KnifeAndTowel s;
  const PackedScene scene = packed_scene(*s.model, s.episode(), {});
  const RenderOptions options{320, 240};
  const auto rgb = render_rgb(scene, options);
  ASSERT_EQ(rgb.size(), 320u * 240u * 3u);
  EXPECT_LT(share_near(rgb, 0xffffff, 2), 0.97);  // not blank
  // Shading darkens the faces, so compare hues loosely: reddish (knife) and pinkish (towel)
  // pixels both appear, and the background stays the majority.
  std::size_t red = 0, pink = 0;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    const int r = rgb[i], g = rgb[i + 1], b = rgb[i + 2];
    if (r > 80 && r > 2 * g && r > 2 * b) ++red;
    if (r > 120 && b > 70 && g < r - 40 && b > g) ++pink;
  }
  EXPECT_GT(red, 100u);
  EXPECT_GT(pink, 100u);
  EXPECT_GT(share_near(rgb, 0xffffff, 2), 0.3);

  test::TempDir dir;
  write_png(scene, dir / "view.png", options);
  const cv::Mat png = cv::imread((dir / "view.png").string(), cv::IMREAD_COLOR);
  ASSERT_EQ(png.cols, 320);
  ASSERT_EQ(png.rows, 240);
  // Same pixels as rendered (BGR in OpenCV).
  const cv::Vec3b first = png.at<cv::Vec3b>(120, 160);
  const std::size_t k = (120u * 320u + 160u) * 3u;
  EXPECT_EQ(first[2], rgb[k]);
  EXPECT_EQ(first[1], rgb[k + 1]);
  EXPECT_EQ(first[0], rgb[k + 2]);
  EXPECT_THROW(render_rgb(scene, {8, 240}), Error);
}

}  // namespace
}  // namespace opapack::viz
