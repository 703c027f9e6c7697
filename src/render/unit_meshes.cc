// The unit meshes the renderer scales and places for every solid (render/unit_meshes.h), drawn with
// legacy GL immediate-mode calls, each inside the display list the renderer compiles it into once.
// Outward normals throughout (the renderer lights one side only).
#include "render/unit_meshes.h"

#include <GL/gl.h>

#include <Eigen/Dense>
#include <cmath>
#include <utility>

namespace hummingbird {
namespace {

constexpr int kSegments = 24;  // Around cylinders, discs and spheres.

}  // namespace

// Unit cylinder: radius 1, y from -1 to 1, with caps.
void build_cylinder() {
  glBegin(GL_QUAD_STRIP);
  for (int i = 0; i <= kSegments; ++i) {
    const double a = 2 * M_PI * i / kSegments;
    glNormal3d(std::cos(a), 0, std::sin(a));
    glVertex3d(std::cos(a), 1, std::sin(a));
    glVertex3d(std::cos(a), -1, std::sin(a));
  }
  glEnd();
  for (int side : {1, -1}) {
    glBegin(GL_TRIANGLE_FAN);
    glNormal3d(0, side, 0);
    glVertex3d(0, side, 0);
    for (int i = 0; i <= kSegments; ++i) {
      const double a = side * 2 * M_PI * i / kSegments;
      glVertex3d(std::cos(a), side, std::sin(a));
    }
    glEnd();
  }
}

void build_sphere() {
  for (int j = 0; j < kSegments / 2; ++j) {
    const double t0 = M_PI * j / (kSegments / 2) - M_PI / 2, t1 = M_PI * (j + 1) / (kSegments / 2) - M_PI / 2;
    glBegin(GL_QUAD_STRIP);
    for (int i = 0; i <= kSegments; ++i) {
      const double a = 2 * M_PI * i / kSegments;
      for (double t : {t1, t0}) {
        glNormal3d(std::cos(t) * std::cos(a), std::sin(t), std::cos(t) * std::sin(a));
        glVertex3d(std::cos(t) * std::cos(a), std::sin(t), std::cos(t) * std::sin(a));
      }
    }
    glEnd();
  }
}

void build_cube() {
  static const double n[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  glBegin(GL_QUADS);
  for (const auto& f : n) {
    glNormal3dv(f);
    // Two axes spanning the face.
    const Eigen::Vector3d N(f[0], f[1], f[2]);
    const Eigen::Vector3d A = std::abs(N.x()) > 0 ? Eigen::Vector3d(0, 1, 0) : Eigen::Vector3d(1, 0, 0);
    const Eigen::Vector3d B = N.cross(A);
    for (const auto& [sa, sb] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      const Eigen::Vector3d v = N + sa * A + sb * B;
      glVertex3dv(v.data());
    }
  }
  glEnd();
}

// Unit cone: base radius 1 at y = 0, apex at y = 1.
void build_cone() {
  glBegin(GL_TRIANGLE_FAN);
  glNormal3d(0, 1, 0);
  glVertex3d(0, 1, 0);
  for (int i = 0; i <= kSegments; ++i) {
    const double a = -2 * M_PI * i / kSegments;
    glNormal3d(std::cos(a), 0.5, std::sin(a));
    glVertex3d(std::cos(a), 0, std::sin(a));
  }
  glEnd();
}

}  // namespace hummingbird
