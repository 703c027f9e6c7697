// Legacy (fixed-function) OpenGL on an OSMesa context: unit meshes in display lists, scaled and placed
// by each Primitive's transform; lines and text unlit. The view and projection matrices are computed
// in camera.cc with Eigen and loaded into GL, so project() uses exactly what GL used. Built as the
// module hummingbird_render.so, loaded only by processes that draw (see load_renderer()).
#include "render/renderer.h"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#define STB_EASY_FONT_IMPLEMENTATION
#include <stb_easy_font.h>

namespace hummingbird {
namespace {

constexpr int kSegments = 24;  // Around cylinders, discs and spheres.
const Eigen::Vector3d kBackground(0.96, 0.97, 0.99);
const Eigen::Vector3d kGridColor(0.78, 0.8, 0.84);
const Eigen::Vector3d kPathColor(0.9, 0.75, 0.05);
const Eigen::Vector3d kTargetColor(0.1, 0.7, 0.2);

void load(const Eigen::Matrix4d& M) {
  GLdouble m[16];
  Eigen::Map<Eigen::Matrix4d> view(m);  // Column-major, as GL wants.
  view = M;
  glLoadMatrixd(m);
}

void color(const Eigen::Vector3d& c, double alpha = 1) { glColor4d(c.x(), c.y(), c.z(), alpha); }
void vertex(const Eigen::Vector3d& v) { glVertex3dv(v.data()); }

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
      vertex(v);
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

void multiply(const Eigen::Isometry3d& X) {
  GLdouble m[16];
  Eigen::Map<Eigen::Matrix4d> view(m);
  view = X.matrix();
  glMultMatrixd(m);
}

struct Meshes {
  OSMesaContext ctx = nullptr;
  std::vector<uint8_t> rgba;
  GLuint cylinder = 0, sphere = 0, cube = 0, cone = 0;
};

class OsmesaRenderer final : public Renderer {
 public:
  OsmesaRenderer(int width, int height);
  ~OsmesaRenderer() override;
  void draw(const FrameContent& content) override;
  void read_rgb(std::vector<uint8_t>& out) const override;

 private:
  std::unique_ptr<Meshes> impl_ = std::make_unique<Meshes>();
};

OsmesaRenderer::OsmesaRenderer(int width, int height) : Renderer(width, height) {
  impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!impl_->ctx) throw std::runtime_error("OSMesa could not create a rendering context");
  impl_->rgba.resize(static_cast<size_t>(width) * height * 4);
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->rgba.data(), GL_UNSIGNED_BYTE, width, height))
    throw std::runtime_error("OSMesa could not make its context current");
  auto list = [](void (*build)()) {
    const GLuint id = glGenLists(1);
    glNewList(id, GL_COMPILE);
    build();
    glEndList();
    return id;
  };
  impl_->cylinder = list(build_cylinder);
  impl_->sphere = list(build_sphere);
  impl_->cube = list(build_cube);
  impl_->cone = list(build_cone);
  glViewport(0, 0, width, height);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_NORMALIZE);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glEnable(GL_LIGHT0);
  glEnable(GL_LIGHT1);
  const GLfloat ambient[] = {0.35f, 0.35f, 0.35f, 1}, diffuse[] = {0.7f, 0.7f, 0.7f, 1};
  const GLfloat fill[] = {0.25f, 0.25f, 0.28f, 1};
  glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightfv(GL_LIGHT1, GL_DIFFUSE, fill);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glEnable(GL_LINE_SMOOTH);
  glHint(GL_LINE_SMOOTH_HINT, GL_NICEST);
  set_camera(Camera{});
}

OsmesaRenderer::~OsmesaRenderer() {
  if (!impl_->ctx) return;
  for (GLuint id : {impl_->cylinder, impl_->sphere, impl_->cube, impl_->cone}) glDeleteLists(id, 1);
  OSMesaDestroyContext(impl_->ctx);
}

void OsmesaRenderer::draw(const FrameContent& content) {
  glClearColor(kBackground.x(), kBackground.y(), kBackground.z(), 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glMatrixMode(GL_PROJECTION);
  load(projection_);
  glMatrixMode(GL_MODELVIEW);
  // Lights fixed relative to the camera: a key light from above-left, a fill from the right.
  glLoadIdentity();
  const GLfloat key[] = {-0.4f, 0.8f, 0.6f, 0}, fill[] = {0.7f, -0.2f, 0.5f, 0};
  glLightfv(GL_LIGHT0, GL_POSITION, key);
  glLightfv(GL_LIGHT1, GL_POSITION, fill);
  load(view_);

  // Ground grid on the plane z = grid.z (frame 0), unlit.
  glDisable(GL_LIGHTING);
  glLineWidth(1);
  color(kGridColor);
  glBegin(GL_LINES);
  const Grid& g = grid_;
  const int n = static_cast<int>(std::ceil(g.half_extent / g.spacing));
  for (int i = -n; i <= n; ++i) {
    const double a = i * g.spacing;
    glVertex3d(g.center.x() + a, g.center.y() - n * g.spacing, g.center.z());
    glVertex3d(g.center.x() + a, g.center.y() + n * g.spacing, g.center.z());
    glVertex3d(g.center.x() - n * g.spacing, g.center.y() + a, g.center.z());
    glVertex3d(g.center.x() + n * g.spacing, g.center.y() + a, g.center.z());
  }
  glEnd();

  // The path flown so far, and the target as a small cross with its drop line to the grid.
  if (content.path.size() > 1) {
    glLineWidth(2.5f);
    color(kPathColor);
    glBegin(GL_LINE_STRIP);
    for (const auto& p : content.path) vertex(p);
    glEnd();
  }
  if (content.target) {
    const Eigen::Vector3d& t = *content.target;
    glLineWidth(2);
    color(kTargetColor);
    glBegin(GL_LINES);
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d(k) = 0.08;
      vertex(t - d);
      vertex(t + d);
    }
    vertex(t);
    vertex(Eigen::Vector3d(t.x(), t.y(), g.center.z()));
    glEnd();
  }

  // The model's primitives: lines, points and frames unlit, solids lit.
  for (const Primitive& p : content.primitives) {
    using K = Primitive::Kind;
    glLineWidth(static_cast<float>(p.line_width));
    if (p.kind == K::kLine || p.kind == K::kArrow || p.kind == K::kPoint || p.kind == K::kFrame ||
        p.kind == K::kText) {
      glDisable(GL_LIGHTING);
      if (p.kind == K::kLine || p.kind == K::kArrow) {  // An arrow is drawn as its shaft.
        color(p.color, p.opacity);
        glBegin(GL_LINES);
        vertex(p.p1);
        vertex(p.p2);
        glEnd();
      } else if (p.kind == K::kPoint) {
        glPointSize(4);
        color(p.color, p.opacity);
        glBegin(GL_POINTS);
        vertex(p.p1);
        glEnd();
      } else if (p.kind == K::kFrame) {
        // Body axes triad: x red, y green, z blue.
        glLineWidth(3);
        glBegin(GL_LINES);
        for (int k = 0; k < 3; ++k) {
          Eigen::Vector3d c = Eigen::Vector3d::Zero();
          c(k) = 0.9;
          color(c);
          vertex(p.X_0D.translation());
          vertex(p.X_0D.translation() + p.X_0D.linear().col(k) * p.size(0));
        }
        glEnd();
      }
      continue;  // Text decorations in the scene are not drawn; the overlay carries text.
    }
    glEnable(GL_LIGHTING);
    color(p.color, p.opacity);
    glPushMatrix();
    multiply(p.X_0D);
    glPolygonMode(GL_FRONT_AND_BACK, p.wireframe ? GL_LINE : GL_FILL);
    // One of the unit meshes, scaled to the primitive's size in its own frame.
    auto mesh = [](GLuint list, double sx, double sy, double sz) {
      glScaled(sx, sy, sz);
      glCallList(list);
    };
    const Eigen::Vector3d& d = p.size;
    switch (p.kind) {
      case K::kBox:
        mesh(impl_->cube, d.x(), d.y(), d.z());
        break;
      case K::kCylinder:
        mesh(impl_->cylinder, d.x(), d.y(), d.z());
        break;
      case K::kSphere:
        mesh(impl_->sphere, d.x(), d.x(), d.x());
        break;
      case K::kEllipsoid:
        mesh(impl_->sphere, d.x(), d.y(), d.z());
        break;
      case K::kCircle:  // A flat disc in the shape's xy plane.
        glRotated(90, 1, 0, 0);
        mesh(impl_->cylinder, d.x(), 1e-4, d.x());
        break;
      case K::kCone:
        mesh(impl_->cone, d.x(), d.y(), d.x());
        break;
      case K::kTorus:  // Drawn as a flat ring: close enough for a marker.
        glRotated(90, 1, 0, 0);
        mesh(impl_->cylinder, d.x(), d.y(), d.x());
        break;
      default:
        break;
    }
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glPopMatrix();
  }

  // Text overlay in pixels (stb_easy_font: quads of 16-byte vertices), 2x scale.
  if (!content.overlay.empty()) {
    glDisable(GL_LIGHTING);
    glDisable(GL_DEPTH_TEST);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, width_, height_, 0, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glScaled(2, 2, 1);
    static char buffer[99999];
    float y = 8;
    glEnableClientState(GL_VERTEX_ARRAY);
    color(Eigen::Vector3d(0.15, 0.15, 0.2));
    for (const std::string& line : content.overlay) {
      const int quads =
          stb_easy_font_print(8, y, const_cast<char*>(line.c_str()), nullptr, buffer, sizeof buffer);
      glVertexPointer(2, GL_FLOAT, 16, buffer);
      glDrawArrays(GL_QUADS, 0, quads * 4);
      y += 12;
    }
    glDisableClientState(GL_VERTEX_ARRAY);
    glEnable(GL_DEPTH_TEST);
  }
  glFinish();
}

void OsmesaRenderer::read_rgb(std::vector<uint8_t>& out) const {
  out.resize(static_cast<size_t>(width_) * height_ * 3);
  const uint8_t* src = impl_->rgba.data();
  for (int y = 0; y < height_; ++y) {
    const uint8_t* row = src + static_cast<size_t>(height_ - 1 - y) * width_ * 4;
    uint8_t* dst = out.data() + static_cast<size_t>(y) * width_ * 3;
    for (int x = 0; x < width_; ++x) {
      dst[3 * x] = row[4 * x];
      dst[3 * x + 1] = row[4 * x + 1];
      dst[3 * x + 2] = row[4 * x + 2];
    }
  }
}

}  // namespace
}  // namespace hummingbird

// The module's entry points, found by load_renderer() with dlsym. C++ types cross here: the module
// is built with the program, from the same sources, and its version is checked before use.
extern "C" __attribute__((visibility("default"))) const char* hb_render_module_version() {
  return HB_VERSION;
}
extern "C" __attribute__((visibility("default"))) hummingbird::Renderer* hb_render_module_create(
    int width, int height, char* error, unsigned long error_size) {
  try {
    return new hummingbird::OsmesaRenderer(width, height);
  } catch (const std::exception& e) {
    std::snprintf(error, error_size, "%s", e.what());
    return nullptr;
  }
}
