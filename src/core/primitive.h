// What a renderer draws, as plain data: Simbody's DecorativeGeometry translated into shapes placed in
// frame 0. The model produces these (src/model/decorations.cc); the OSMesa renderer consumes them, so
// the renderer needs no Simbody and any decoration a scene adds is drawn without renderer changes.
#pragma once

#include <Eigen/Geometry>
#include <string>

namespace hummingbird {

struct Primitive {
  enum class Kind {
    kBox,
    kCylinder,
    kSphere,
    kEllipsoid,
    kLine,
    kArrow,
    kFrame,
    kCircle,
    kCone,
    kTorus,
    kPoint,
    kText
  };
  Kind kind = Kind::kBox;
  Eigen::Isometry3d X_0D = Eigen::Isometry3d::Identity();  // Shape frame in frame 0.
  Eigen::Vector3d size = Eigen::Vector3d::Ones();  // Box: half-lengths; cylinder: (radius, half-height, -)
                                                   // along the shape's y; sphere/circle: (radius, -, -);
                                                   // ellipsoid: radii; frame: (axis length, -, -);
                                                   // cone: (base radius, height, -) along its y;
                                                   // torus: (ring radius, tube radius, -).
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero();    // Line/arrow: end points in frame 0.
  Eigen::Vector3d p2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d color{0.7, 0.7, 0.7};  // RGB in [0, 1].
  double opacity = 1;
  double line_width = 1;  // Pixels.
  bool wireframe = false;
  std::string text;
};

}  // namespace hummingbird
