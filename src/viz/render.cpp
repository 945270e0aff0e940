#include "opapack/viz/render.hpp"

#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "opapack/core/error.hpp"
#include "opapack/core/io.hpp"

namespace opapack::viz {
namespace {

// The viewer page's opening camera (viewer.js): up is z, 40 deg vertical field of view.
constexpr double kFovYDeg = 40.0;

Eigen::Matrix4d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

void colour(unsigned rgb) {
  glColor3ub(static_cast<GLubyte>((rgb >> 16) & 255u), static_cast<GLubyte>((rgb >> 8) & 255u), static_cast<GLubyte>(rgb & 255u));
}

// OSMesa keeps one current context per thread; the GL state here is global to it, so renders are
// serialised.
std::mutex render_mutex;

}  // namespace

std::vector<std::uint8_t> render_rgb(const PackedScene& scene, const RenderOptions& options) {
  const auto check = [](int pixels, const char* field) {
    if (pixels < 16 || pixels > 8192) throw_usage(std::string("render ") + field + " " + std::to_string(pixels) + " must be 16..8192 pixels");
  };
  check(options.width, "width");
  check(options.height, "height");
  const int w = options.width, h = options.height;
  std::lock_guard lock(render_mutex);
  OSMesaContext context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (context == nullptr) throw_internal("OSMesa could not create a rendering context");
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  if (!OSMesaMakeCurrent(context, rgba.data(), GL_UNSIGNED_BYTE, w, h)) {
    OSMesaDestroyContext(context);
    throw_internal("OSMesa could not bind its rendering buffer");
  }

  const auto [W, L, H] = scene.container_m;
  glViewport(0, 0, w, h);
  glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  const double near_m = 0.01, far_m = 20.0;
  const double top = near_m * std::tan(kFovYDeg * M_PI / 360.0), right = top * w / h;
  glFrustum(-right, right, -top, top, near_m, far_m);
  glMatrixMode(GL_MODELVIEW);
  // Several boxes stand side by side along x: the camera frames them all, as it frames one.
  const double span = scene.width_m(), centre_x = span / 2, extra = std::max(0.0, span - W);
  const Eigen::Matrix4d view = look_at({centre_x + W * 1.4, -L * 1.3 - extra * 0.85, H * 2.6 + extra * 0.45},
                                       {centre_x, L / 2, H / 3}, Eigen::Vector3d::UnitZ());
  glLoadMatrixd(view.data());  // Eigen is column-major, as GL expects

  // Floor, then the objects lit by a headlight and a light from above.
  glColor3ub(232, 232, 232);
  glBegin(GL_QUADS);
  for (const double x0 : scene.box_offsets_x_m) {
    glVertex3d(x0, 0, -1e-4);
    glVertex3d(x0 + W, 0, -1e-4);
    glVertex3d(x0 + W, L, -1e-4);
    glVertex3d(x0, L, -1e-4);
  }
  glEnd();

  glEnable(GL_LIGHTING);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  const GLfloat ambient[] = {0.35f, 0.35f, 0.35f, 1.0f};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  const GLfloat sun_direction[] = {0.5f, -0.4f, 1.0f, 0.0f}, sun[] = {0.55f, 0.55f, 0.55f, 1.0f};
  const GLfloat head_direction[] = {1.9f, -1.3f, 2.6f, 0.0f}, head[] = {0.35f, 0.35f, 0.35f, 1.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, sun_direction);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, sun);
  glLightfv(GL_LIGHT1, GL_POSITION, head_direction);
  glLightfv(GL_LIGHT1, GL_DIFFUSE, head);
  glEnable(GL_LIGHT0);
  glEnable(GL_LIGHT1);
  std::vector<Eigen::Vector3d> centres;
  for (const SceneObject& o : scene.objects) {
    const geometry::TriangleMesh& mesh = *scene.meshes[o.mesh];
    const Eigen::Isometry3d& pose = o.final_pose();
    colour(property_colour(o.properties));
    glBegin(GL_TRIANGLES);
    Eigen::AlignedBox3d box;
    for (const auto& f : mesh.faces) {
      const Eigen::Vector3d a = pose * mesh.vertices[static_cast<std::size_t>(f[0])];
      const Eigen::Vector3d b = pose * mesh.vertices[static_cast<std::size_t>(f[1])];
      const Eigen::Vector3d c = pose * mesh.vertices[static_cast<std::size_t>(f[2])];
      const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
      glNormal3d(n.x(), n.y(), n.z());
      for (const auto* v : {&a, &b, &c}) {
        glVertex3d(v->x(), v->y(), v->z());
        box.extend(*v);
      }
    }
    glEnd();
    centres.push_back(box.center());
  }
  glDisable(GL_LIGHTING);

  colour(0x333333);
  glLineWidth(1.5f);
  glBegin(GL_LINES);
  for (const double x0 : scene.box_offsets_x_m) {
    for (int i = 0; i < 8; ++i) {
      for (int bit : {1, 2, 4}) {
        if ((i & bit) != 0) continue;
        const int j = i | bit;
        glVertex3d(x0 + ((i & 1) ? W : 0.0), (i & 2) ? L : 0.0, (i & 4) ? H : 0.0);
        glVertex3d(x0 + ((j & 1) ? W : 0.0), (j & 2) ? L : 0.0, (j & 4) ? H : 0.0);
      }
    }
  }
  glEnd();
  // Close avoidance pairs stay visible through the objects in front of them.
  glDisable(GL_DEPTH_TEST);
  colour(0xff0000);
  glLineWidth(3.0f);
  glBegin(GL_LINES);
  for (const auto& pair : scene.close_avoidance_pairs) {
    glVertex3d(centres[pair.a].x(), centres[pair.a].y(), centres[pair.a].z());
    glVertex3d(centres[pair.b].x(), centres[pair.b].y(), centres[pair.b].z());
  }
  glEnd();
  glFinish();
  OSMesaDestroyContext(context);

  // GL rows run bottom to top.
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = rgba.data() + static_cast<std::size_t>(h - 1 - y) * static_cast<std::size_t>(w) * 4;
    std::uint8_t* dst = rgb.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w) * 3;
    for (int x = 0; x < w; ++x) {
      for (int k = 0; k < 3; ++k) dst[x * 3 + k] = src[x * 4 + k];
    }
  }
  return rgb;
}

void write_png(const PackedScene& scene, const std::filesystem::path& path, const RenderOptions& options) {
  auto rgb = render_rgb(scene, options);
  cv::Mat image(options.height, options.width, CV_8UC3, rgb.data());
  cv::Mat bgr;
  cv::cvtColor(image, bgr, cv::COLOR_RGB2BGR);
  write_file_atomic(path, [&](const std::filesystem::path& temporary) {
    bool written = false;
    try {
      // imwrite picks the format by extension: name the temporary file .png whatever the target is called.
      const auto png = temporary.string() + (temporary.extension() == ".png" ? "" : ".png");
      written = cv::imwrite(png, bgr);
      if (written && png != temporary.string()) std::filesystem::rename(png, temporary);
    } catch (const cv::Exception&) {
      written = false;  // reported below with the file's name
    }
    if (!written) throw_output(path.string(), "cannot write the PNG file");
  });
}

}  // namespace opapack::viz
