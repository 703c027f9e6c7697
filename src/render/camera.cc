// The GL-free half of rendering: the camera maths of render/camera.h (look_at and a symmetric
// perspective, as gluLookAt and gluPerspective define them, computed with Eigen; project() applies
// both and the viewport), the Renderer base, and the loader of the OSMesa module. A process links
// this without OSMesa (and so without LLVM).
#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "render/camera.h"
#include "render/renderer.h"

namespace hummingbird {

Eigen::Matrix4d view_matrix(const Camera& c) {
  const Eigen::Vector3d f = (c.target - c.eye).normalized();
  // Looking along up (a top-down camera): take frame 0's +x as the screen's up instead, so the view
  // stays defined and the picture is drawn (north up on a map).
  Eigen::Vector3d up = c.up;
  if (f.cross(up).norm() < 1e-6 * up.norm()) up = Eigen::Vector3d::UnitX();
  if (f.cross(up).norm() < 1e-6) up = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
  V.block<1, 3>(0, 0) = s.transpose();
  V.block<1, 3>(1, 0) = u.transpose();
  V.block<1, 3>(2, 0) = -f.transpose();
  V(0, 3) = -s.dot(c.eye);
  V(1, 3) = -u.dot(c.eye);
  V(2, 3) = f.dot(c.eye);
  return V;
}

Eigen::Matrix4d projection_matrix(const Camera& c, double aspect) {
  const double range = (c.target - c.eye).norm();
  const double near = range / 100, far = range * 20;
  const double f = 1 / std::tan(c.fov_y_deg * M_PI / 360);
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = f / aspect;
  P(1, 1) = f;
  P(2, 2) = (far + near) / (near - far);
  P(2, 3) = 2 * far * near / (near - far);
  P(3, 2) = -1;
  return P;
}

Eigen::Vector2d project(const Camera& c, int width, int height, const Eigen::Vector3d& p) {
  const Eigen::Vector4d clip = projection_matrix(c, double(width) / height) * view_matrix(c) * p.homogeneous();
  const Eigen::Vector2d ndc = clip.head<2>() / clip.w();
  return {(ndc.x() + 1) / 2 * width, (1 - ndc.y()) / 2 * height};
}

double depth(const Camera& c, const Eigen::Vector3d& p) {
  return (p - c.eye).dot((c.target - c.eye).normalized());
}

Eigen::Vector3d default_eye_direction() { return Eigen::Vector3d(-1.0, -0.75, -0.7).normalized(); }

Camera frame_points(const std::vector<Eigen::Vector3d>& points, double margin, double aspect) {
  Eigen::Vector3d lo = points.empty() ? Eigen::Vector3d::Zero() : points.front(), hi = lo;
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Camera c;
  c.target = (lo + hi) / 2;
  const double radius = (hi - lo).norm() / 2 + margin;
  const double half_fov = std::min(c.fov_y_deg, c.fov_y_deg * aspect) * M_PI / 360;
  c.eye = c.target + default_eye_direction() * radius / std::sin(half_fov);
  return c;
}

Renderer::Renderer(int width, int height) : width_(width), height_(height) {}

void Renderer::set_camera(const Camera& camera) { camera_ = camera; }

Eigen::Vector2d Renderer::project(const Eigen::Vector3d& p) const {
  return hummingbird::project(camera_, width_, height_, p);
}

namespace {

using VersionFn = const char* (*)();
using CreateFn = Renderer* (*)(int, int, char*, unsigned long);
CreateFn g_create = nullptr;
std::atomic<bool> g_loaded{false};

std::string exe_dir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  std::string path(buf, static_cast<size_t>(n));
  return path.substr(0, path.find_last_of('/'));
}

// dlopen()s the first module found; its version must be this program's.
CreateFn open_module() {
  const std::string dir = exe_dir();
  const std::string name = "hummingbird_render.so";
  std::string tried;
  for (const std::string& path : {dir + "/" + name, dir + "/../" + name, dir + "/../../" + name,
                                  dir + "/../lib/hummingbird/" + name,
                                  std::string(HB_INSTALL_RENDER_DIR) + "/" + name}) {
    if (::access(path.c_str(), F_OK) != 0) {
      tried += "\n  " + path + ": not there";
      continue;
    }
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      tried += "\n  " + path + ": " + ::dlerror();
      continue;
    }
    const auto version = reinterpret_cast<VersionFn>(::dlsym(handle, "hb_render_module_version"));
    const auto create = reinterpret_cast<CreateFn>(::dlsym(handle, "hb_render_module_create"));
    if (!version || !create || std::string(version()) != HB_VERSION) {
      tried += "\n  " + path + ": not the rendering module of hummingbird " HB_VERSION;
      ::dlclose(handle);
      continue;
    }
    return create;  // Kept loaded for the life of the process.
  }
  throw std::runtime_error("the rendering module " + name + " was not found:" + tried);
}

}  // namespace

std::unique_ptr<Renderer> load_renderer(int width, int height) {
  static std::mutex mutex;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (!g_create) g_create = open_module();
    g_loaded = true;
  }
  char error[512] = "";
  std::unique_ptr<Renderer> r(g_create(width, height, error, sizeof error));
  if (!r) throw std::runtime_error(error);
  return r;
}

bool renderer_loaded() { return g_loaded; }

}  // namespace hummingbird
