// The viewer's scene (what the page reads) and the page itself. The page running in a browser
// is tested in tests/viz/browser_test.cpp.
#include <gtest/gtest.h>

#include <cstring>

#include "knife_and_towel.hpp"
#include "opapack/viz/viewer.hpp"

namespace opapack::viz {
namespace {

std::string decode_base64(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned buffer = 0;
  int bits = 0;
  for (const char c : text) {
    if (c == '=') break;
    buffer = (buffer << 6) | static_cast<unsigned>(alphabet.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((buffer >> bits) & 0xffu);
    }
  }
  return out;
}

TEST(Viewer, SceneHoldsObjectsMeshesLoadsAndTheCloseAvoidancePairs) {
  KnifeAndTowel s;
  const auto scene = viewer_scene(packed_scene(*s.model, s.episode(), {}), {{"compactness", 0.1}}, "hm", "two knives and a towel");
  EXPECT_EQ(scene.at("format"), "opapack-viewer-scene");
  EXPECT_EQ(scene.at("container").at("size_m"), nlohmann::json({0.10, 0.10, 0.10}));
  ASSERT_EQ(scene.at("objects").size(), 3u);
  ASSERT_EQ(scene.at("meshes").size(), 2u);  // one per distinct catalog object
  const auto& objects = scene.at("objects");
  EXPECT_EQ(objects[0].at("mesh"), objects[2].at("mesh"));
  EXPECT_EQ(objects[0].at("properties"), nlohmann::json({"sharp"}));
  EXPECT_EQ(objects[1].at("properties"), nlohmann::json({"soft"}));
  // The towel rests on the first knife only: the knife carries the towel's whole weight.
  EXPECT_NEAR(objects[0].at("load_kg").get<double>(), objects[1].at("weight_kg").get<double>(), 1e-9);
  EXPECT_EQ(objects[2].at("load_kg").get<double>(), 0.0);
  EXPECT_TRUE(objects[0].at("settled_pose").is_null());  // no physics
  // The planned pose puts the towel's lowest point on the knife's top, 2 cm up.
  const auto& pose = objects[1].at("planned_pose");
  const Eigen::Quaterniond q(pose.at("quaternion_wxyz")[0].get<double>(), pose.at("quaternion_wxyz")[1].get<double>(),
                             pose.at("quaternion_wxyz")[2].get<double>(), pose.at("quaternion_wxyz")[3].get<double>());
  const Eigen::Vector3d t(pose.at("translation_m")[0].get<double>(), pose.at("translation_m")[1].get<double>(),
                          pose.at("translation_m")[2].get<double>());
  double lowest = 1e9;
  for (const auto& v : s.model->object(1).object->mesh.vertices) lowest = std::min(lowest, (q * v + t).z());
  EXPECT_NEAR(lowest, 0.02, 1e-6);
  // Towel on knife: an avoidance pair at distance 0. The second knife is 2 cm away: not close.
  ASSERT_EQ(scene.at("close_pairs").size(), 1u);
  EXPECT_EQ(scene.at("close_pairs")[0][0], 0);
  EXPECT_EQ(scene.at("close_pairs")[0][1], 1);
  EXPECT_EQ(scene.at("close_pairs")[0][2].get<double>(), 0.0);

  const auto& knife = s.model->object(0).object->mesh;
  const auto& mesh = scene.at("meshes")[objects[0].at("mesh").get<std::size_t>()];
  const std::string positions = decode_base64(mesh.at("positions"));
  const std::string indices = decode_base64(mesh.at("indices"));
  ASSERT_EQ(positions.size(), knife.vertices.size() * 3 * sizeof(float));
  ASSERT_EQ(indices.size(), knife.faces.size() * 3 * sizeof(std::uint32_t));
  float first[3];
  std::memcpy(first, positions.data(), sizeof first);
  for (int d = 0; d < 3; ++d) EXPECT_FLOAT_EQ(first[d], static_cast<float>(knife.vertices[0][d]));
  std::uint32_t last_index = 0;
  std::memcpy(&last_index, indices.data() + indices.size() - sizeof last_index, sizeof last_index);
  EXPECT_EQ(last_index, static_cast<std::uint32_t>(knife.faces.back()[2]));
}

TEST(Viewer, PageInlinesTheSceneAndThreeJsAndNeedsNoNetwork) {
  if (!viewer_available()) GTEST_SKIP() << "built with -DOPAPACK_BUILD_VIEWER=OFF";
  KnifeAndTowel s;
  const auto scene = viewer_scene(packed_scene(*s.model, s.episode(), {}), {{"compactness", 0.1}}, "hm", "a title");
  const std::string page = viewer_html(scene);
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("Three.js Authors"), std::string::npos);  // the bundled library's licence
  EXPECT_EQ(page.find("/*OPAPACK_SCENE*/"), std::string::npos);
  EXPECT_EQ(page.find("/*OPAPACK_BUNDLE*/"), std::string::npos);
  EXPECT_EQ(page.find(" src="), std::string::npos);  // no script, style or image is fetched
  EXPECT_EQ(page.find("<link"), std::string::npos);
  // The object named "towel </script> cloth" cannot end the scene's script element.
  EXPECT_EQ(page.find("towel </script>"), std::string::npos);
  EXPECT_NE(page.find("towel <\\/script> cloth"), std::string::npos);
  const auto start = page.find("window.OPAPACK_SCENE = ") + std::strlen("window.OPAPACK_SCENE = ");
  const auto end = page.find(";</script>", start);
  std::string embedded = page.substr(start, end - start);
  for (auto at = embedded.find("<\\/"); at != std::string::npos; at = embedded.find("<\\/", at)) embedded.replace(at, 3, "</");
  EXPECT_EQ(nlohmann::json::parse(embedded), scene);

  test::TempDir dir;
  write_viewer_html(scene, dir / "view.html");
  EXPECT_EQ(test::read_file(dir / "view.html"), page);
}

}  // namespace
}  // namespace opapack::viz
