// The GL-free half of rendering: the camera maths of render/camera.h (look_at and a symmetric
// perspective, as gluLookAt and gluPerspective define them, computed with Eigen; project() applies
// both and the viewport) and the Renderer base. The module links this too; the loader of the module
// is render/module_loader.cc.
#include "render/camera.h"

#include <algorithm>
#include <cmath>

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

}  // namespace hummingbird
