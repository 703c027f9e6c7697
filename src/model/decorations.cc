// The visitor: each implement*Geometry() fills one Primitive with the shape's frame composed onto its
// body's, its scale factors applied, its colour and opacity.
#include "model/decorations.h"

namespace hummingbird {
namespace {

Eigen::Vector3d eig(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }

Eigen::Isometry3d iso(const SimTK::Transform& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = X.R()[r][c];
  out.translation() = eig(X.p());
  return out;
}

class ToPrimitives : public SimTK::DecorativeGeometryImplementation {
 public:
  ToPrimitives(const SimTK::Transform& X_0B, std::vector<Primitive>& out) : X_0B_(X_0B), out_(out) {}

  void implementPointGeometry(const SimTK::DecorativePoint& g) override {
    Primitive& p = add(g, Primitive::Kind::kPoint);
    p.p1 = eig(X_0D(g) * g.getPoint());
  }
  void implementLineGeometry(const SimTK::DecorativeLine& g) override {
    Primitive& p = add(g, Primitive::Kind::kLine);
    p.p1 = eig(X_0D(g) * g.getPoint1());
    p.p2 = eig(X_0D(g) * g.getPoint2());
  }
  void implementBrickGeometry(const SimTK::DecorativeBrick& g) override {
    add(g, Primitive::Kind::kBox).size = scaled(g, g.getHalfLengths());
  }
  void implementCylinderGeometry(const SimTK::DecorativeCylinder& g) override {
    add(g, Primitive::Kind::kCylinder).size =
        scaled(g, SimTK::Vec3(g.getRadius(), g.getHalfHeight(), g.getRadius()));
  }
  void implementCircleGeometry(const SimTK::DecorativeCircle& g) override {
    add(g, Primitive::Kind::kCircle).size = scaled(g, SimTK::Vec3(g.getRadius()));
  }
  void implementSphereGeometry(const SimTK::DecorativeSphere& g) override {
    add(g, Primitive::Kind::kSphere).size = scaled(g, SimTK::Vec3(g.getRadius()));
  }
  void implementEllipsoidGeometry(const SimTK::DecorativeEllipsoid& g) override {
    add(g, Primitive::Kind::kEllipsoid).size = scaled(g, g.getRadii());
  }
  void implementFrameGeometry(const SimTK::DecorativeFrame& g) override {
    add(g, Primitive::Kind::kFrame).size = scaled(g, SimTK::Vec3(g.getAxisLength()));
  }
  void implementTextGeometry(const SimTK::DecorativeText& g) override {
    Primitive& p = add(g, Primitive::Kind::kText);
    p.text = g.getText();
  }
  void implementArrowGeometry(const SimTK::DecorativeArrow& g) override {
    Primitive& p = add(g, Primitive::Kind::kArrow);
    p.p1 = eig(X_0D(g) * g.getStartPoint());
    p.p2 = eig(X_0D(g) * g.getEndPoint());
    p.size = Eigen::Vector3d(g.getTipLength(), 0, 0);
  }
  void implementConeGeometry(const SimTK::DecorativeCone& g) override {
    Primitive& p = add(g, Primitive::Kind::kCone);
    // A Simbody cone: base centre, direction, height, base radius. Place its frame at the base, y along it.
    const SimTK::Rotation R(SimTK::UnitVec3(g.getDirection()), SimTK::YAxis);
    p.X_0D = iso(X_0D(g) * SimTK::Transform(R, g.getOrigin()));
    p.size = Eigen::Vector3d(g.getBaseRadius(), g.getHeight(), 0);
  }
  void implementTorusGeometry(const SimTK::DecorativeTorus& g) override {
    add(g, Primitive::Kind::kTorus).size = Eigen::Vector3d(g.getTorusRadius(), g.getTubeRadius(), 0);
  }
  // Meshes are not drawn: nothing in our models uses them.
  void implementMeshGeometry(const SimTK::DecorativeMesh&) override {}
  void implementMeshFileGeometry(const SimTK::DecorativeMeshFile&) override {}

 private:
  SimTK::Transform X_0D(const SimTK::DecorativeGeometry& g) const { return X_0B_ * g.getTransform(); }

  Eigen::Vector3d scaled(const SimTK::DecorativeGeometry& g, const SimTK::Vec3& v) const {
    SimTK::Vec3 s = g.getScaleFactors();
    for (int i = 0; i < 3; ++i)
      if (s[i] <= 0) s[i] = 1;  // Simbody's "unset" is -1.
    return Eigen::Vector3d(v[0] * s[0], v[1] * s[1], v[2] * s[2]);
  }

  Primitive& add(const SimTK::DecorativeGeometry& g, Primitive::Kind kind) {
    Primitive p;
    p.kind = kind;
    p.X_0D = iso(X_0D(g));
    const SimTK::Vec3 c = g.getColor();
    if (c[0] >= 0) p.color = eig(c);  // Unset colour is -1: keep the default grey.
    p.opacity = g.getOpacity() < 0 ? 1 : g.getOpacity();
    p.line_width = g.getLineThickness() < 0 ? 1 : g.getLineThickness();
    p.wireframe = g.getRepresentation() == SimTK::DecorativeGeometry::DrawWireframe;
    out_.push_back(p);
    return out_.back();
  }

  SimTK::Transform X_0B_;
  std::vector<Primitive>& out_;
};

}  // namespace

void append_primitives(const SimTK::DecorativeGeometry& g, const SimTK::Transform& X_0B,
                       std::vector<Primitive>& out) {
  ToPrimitives visitor(X_0B, out);
  g.implementGeometry(visitor);
}

}  // namespace hummingbird
