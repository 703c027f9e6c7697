// Legacy (fixed-function) OpenGL on an OSMesa context: unit meshes in display lists, scaled and placed
// by each Primitive's transform. One frame, in order:
// 1 the vehicle's shadow on the ground plane (each solid flattened along the key light, in the
//   background's colour darkened, its edge softened by the supersampling), then the grid over it;
// 2 the world-axes triad, the path, the target; the solids, lit per vertex by a key light fixed in
//   frame 0 (so light and shadow agree) and ambient; the body axes on top of everything;
// 3 with anti-aliasing, all of that is drawn at 2 x 2 the size and box-filtered down; then the
//   screen-space part is composited in software at the frame's size (render/overlay.h): the model's
//   text primitives as labels at their projected points, and the overlay panel.
// The view and projection matrices come from render/camera.h, so project() uses exactly what GL used.
// Built as the module hummingbird_render.so, loaded only by processes that draw (see load_renderer()).
#include "render/renderer.h"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "core/vehicle_look.h"
#include "render/overlay.h"
#include "render/unit_meshes.h"

namespace hummingbird {
namespace {

constexpr int kSupersample = 2;         // Samples per pixel along each axis with anti-aliasing.
constexpr int kMaxSupersampled = 8192;  // Largest supersampled buffer side (pixels).
const Eigen::Vector3d kBackground(0.96, 0.97, 0.99);
const Eigen::Vector3d kGridColor(0.74, 0.76, 0.8);
const Eigen::Vector3d kPathColor(0.35, 0.35, 0.42);
const Eigen::Vector3d kTargetColor = look::kTarget;
const Eigen::Vector3d kAxisLabelColor(0.12, 0.12, 0.16);
// Toward the key light, in frame 0 (z down, so -z is up): high above, a little behind-left of the
// default camera, so lit faces face the viewer and the shadow falls below the vehicle on screen.
const Eigen::Vector3d kToKeyLight = Eigen::Vector3d(-0.3, -0.2, -1.0).normalized();
constexpr double kShadowDarkening = 0.28;
constexpr double kAheadDepthShift = 3e-5;  // See draw_world_marks.  // The share of the ground's light the shadow takes.

void load(const Eigen::Matrix4d& M) {
  GLdouble m[16];
  Eigen::Map<Eigen::Matrix4d> view(m);  // Column-major, as GL wants.
  view = M;
  glLoadMatrixd(m);
}

void multiply(const Eigen::Matrix4d& M) {
  GLdouble m[16];
  Eigen::Map<Eigen::Matrix4d> view(m);
  view = M;
  glMultMatrixd(m);
}

void color(const Eigen::Vector3d& c, double alpha = 1) { glColor4d(c.x(), c.y(), c.z(), alpha); }
void vertex(const Eigen::Vector3d& v) { glVertex3dv(v.data()); }

bool is_solid(Primitive::Kind k) {
  using K = Primitive::Kind;
  return k == K::kBox || k == K::kCylinder || k == K::kSphere || k == K::kEllipsoid || k == K::kCircle ||
         k == K::kCone || k == K::kTorus;
}

// Flattens frame 0 onto the plane z = z_ground along the direction of the light (away from it).
Eigen::Matrix4d shadow_matrix(const Eigen::Vector3d& to_light, double z_ground) {
  const Eigen::Vector3d d = -to_light;  // Light travels along d; d.z() > 0 (downward).
  Eigen::Matrix4d S = Eigen::Matrix4d::Identity();
  S(0, 2) = -d.x() / d.z();
  S(0, 3) = d.x() / d.z() * z_ground;
  S(1, 2) = -d.y() / d.z();
  S(1, 3) = d.y() / d.z() * z_ground;
  S(2, 2) = 0;
  S(2, 3) = z_ground;
  return S;
}

struct Impl {
  OSMesaContext ctx = nullptr;
  std::vector<uint8_t> rgba;     // What GL draws into: width x height, or 2 x 2 that with AA.
  std::vector<uint8_t> rgb_out;  // The last frame, RGB, top to bottom, at the frame's size.
  int bound_w = 0, bound_h = 0;
  GLuint cylinder = 0, sphere = 0, cube = 0, cone = 0;

  // Binds a buffer of w x h pixels (only when the size changes).
  void bind(int w, int h) {
    if (w == bound_w && h == bound_h) return;
    rgba.assign(static_cast<size_t>(w) * h * 4, 0);
    if (!OSMesaMakeCurrent(ctx, rgba.data(), GL_UNSIGNED_BYTE, w, h))
      throw std::runtime_error("OSMesa could not make its context current");
    bound_w = w;
    bound_h = h;
  }
  void mesh(const Primitive& p) const;
};

// One of the unit meshes, scaled to the primitive's size in its own frame (the current matrix is
// the primitive's frame).
void Impl::mesh(const Primitive& p) const {
  using K = Primitive::Kind;
  auto draw = [](GLuint list, double sx, double sy, double sz) {
    glScaled(sx, sy, sz);
    glCallList(list);
  };
  const Eigen::Vector3d& d = p.size;
  switch (p.kind) {
    case K::kBox:
      draw(cube, d.x(), d.y(), d.z());
      break;
    case K::kCylinder:
      draw(cylinder, d.x(), d.y(), d.z());
      break;
    case K::kSphere:
      draw(sphere, d.x(), d.x(), d.x());
      break;
    case K::kEllipsoid:
      draw(sphere, d.x(), d.y(), d.z());
      break;
    case K::kCircle:  // A flat disc in the shape's xy plane.
      glRotated(90, 1, 0, 0);
      draw(cylinder, d.x(), 1e-4, d.x());
      break;
    case K::kCone:
      draw(cone, d.x(), d.y(), d.x());
      break;
    case K::kTorus:  // Drawn as a flat ring: close enough for a marker.
      glRotated(90, 1, 0, 0);
      draw(cylinder, d.x(), d.y(), d.x());
      break;
    default:
      break;
  }
}

// The projection and the view of camera; the fill light fixed to the camera (set with an identity
// modelview), the key light fixed in frame 0 (set after the view), so the shadow falls where the
// lighting says.
void set_view(const Camera& camera, double aspect) {
  glMatrixMode(GL_PROJECTION);
  load(projection_matrix(camera, aspect));
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  const GLfloat fill[] = {0.6f, -0.3f, 0.75f, 0};
  glLightfv(GL_LIGHT1, GL_POSITION, fill);
  const Eigen::Matrix4d view = view_matrix(camera);
  load(view);
  const GLfloat key[] = {float(kToKeyLight.x()), float(kToKeyLight.y()), float(kToKeyLight.z()), 0};
  glLightfv(GL_LIGHT0, GL_POSITION, key);
}

// The grid's lines in each direction from its centre.
int grid_lines(const Grid& g) { return static_cast<int>(std::ceil(g.half_extent / g.spacing)); }

// Step 1: the ground under everything (it never hides what is drawn later): the vehicle's shadow,
// then the grid lines over it. s: buffer pixels per frame pixel.
void draw_ground(const Impl& m, const FrameContent& content, const Grid& g, int s) {
  const int n = grid_lines(g);
  const double half = n * g.spacing, zg = g.center.z();
  glDisable(GL_LIGHTING);
  glDisable(GL_BLEND);    // Opaque surfaces skip blending: fill rate is what a software renderer spends.
  glDepthMask(GL_FALSE);  // The ground is under everything: it never hides what is drawn later.
  glDisable(GL_DEPTH_TEST);
  if (content.shadow) {
    // The ground is the plain background, so the shadow is one opaque colour (the background
    // darkened), drawn before the grid: overlapping solids darken it once, with no blending, and
    // supersampling softens its edge.
    color((1 - kShadowDarkening) * kBackground);
    glPushMatrix();
    multiply(shadow_matrix(kToKeyLight, zg));
    for (const Primitive& p : content.primitives) {
      if (!is_solid(p.kind) || p.opacity <= 0) continue;
      glPushMatrix();
      multiply(p.X_0D.matrix());
      m.mesh(p);
      glPopMatrix();
    }
    glPopMatrix();
  }
  glLineWidth(static_cast<float>(s));
  color(kGridColor);
  glBegin(GL_LINES);
  for (int i = -n; i <= n; ++i) {
    const double a = i * g.spacing;
    glVertex3d(g.center.x() + a, g.center.y() - half, zg);
    glVertex3d(g.center.x() + a, g.center.y() + half, zg);
    glVertex3d(g.center.x() - half, g.center.y() + a, zg);
    glVertex3d(g.center.x() + half, g.center.y() + a, zg);
  }
  glEnd();
  glDepthMask(GL_TRUE);
  glEnable(GL_DEPTH_TEST);
}

// The world axes at the origin of frame 0 (x red, y green, z blue, pointing down), the path, the
// reference's path to come (green, dashed: 8 pixels on, 8 off), the target as a small cross with its drop
// line to the ground.
void draw_world_marks(const FrameContent& content, const Grid& g, int s) {
  if (g.axes_length > 0) {
    glLineWidth(static_cast<float>(2.5 * s));
    glBegin(GL_LINES);
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d c = Eigen::Vector3d::Constant(0.15), d = Eigen::Vector3d::Zero();
      c(k) = 0.85;
      d(k) = g.axes_length;
      color(c);
      vertex(Eigen::Vector3d::Zero());
      vertex(d);
    }
    glEnd();
  }
  if (content.path.size() > 1) {
    glLineWidth(static_cast<float>(2 * s));
    color(kPathColor);
    glBegin(GL_LINE_STRIP);
    for (const auto& p : content.path) vertex(p);
    glEnd();
  }
  if (content.reference_ahead.size() > 1) {
    // Over the path flown where the two coincide (a circle flown again): its depth is drawn a
    // little nearer (kAheadDepthShift of the depth range: millimetres at the camera's distances).
    glLineWidth(static_cast<float>(3 * s));
    glLineStipple(s, 0x00FF);
    glEnable(GL_LINE_STIPPLE);
    glDepthRange(0, 1 - kAheadDepthShift);
    color(kTargetColor);
    glBegin(GL_LINE_STRIP);
    for (const auto& p : content.reference_ahead) vertex(p);
    glEnd();
    glDepthRange(0, 1);
    glDisable(GL_LINE_STIPPLE);
  }
  if (content.target) {
    const Eigen::Vector3d& t = *content.target;
    glLineWidth(static_cast<float>(2 * s));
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
}

// The model's solids, lit (translucent ones blended).
void draw_solids(const Impl& m, const FrameContent& content) {
  glEnable(GL_LIGHTING);
  for (const Primitive& p : content.primitives) {
    if (!is_solid(p.kind)) continue;
    if (p.opacity < 1)
      glEnable(GL_BLEND);
    else
      glDisable(GL_BLEND);
    color(p.color, p.opacity);
    glPushMatrix();
    multiply(p.X_0D.matrix());
    glPolygonMode(GL_FRONT_AND_BACK, p.wireframe ? GL_LINE : GL_FILL);
    m.mesh(p);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glPopMatrix();
  }
  glDisable(GL_LIGHTING);
}

// The model's lines (an arrow is drawn as its shaft) and points, blended.
void draw_lines_and_points(const FrameContent& content, int s) {
  using K = Primitive::Kind;
  glEnable(GL_BLEND);
  for (const Primitive& p : content.primitives) {
    glLineWidth(static_cast<float>(p.line_width * s));
    if (p.kind == K::kLine || p.kind == K::kArrow) {
      color(p.color, p.opacity);
      glBegin(GL_LINES);
      vertex(p.p1);
      vertex(p.p2);
      glEnd();
    } else if (p.kind == K::kPoint) {
      glPointSize(static_cast<float>(4 * s));
      color(p.color, p.opacity);
      glBegin(GL_POINTS);
      vertex(p.p1);
      glEnd();
    }
  }
}

// Body axes triads: x red, y green, z blue, drawn on top so the arms never hide them.
void draw_body_axes(const FrameContent& content, int s) {
  glDisable(GL_DEPTH_TEST);
  for (const Primitive& p : content.primitives) {
    if (p.kind != Primitive::Kind::kFrame) continue;
    glLineWidth(static_cast<float>(4 * s));
    glBegin(GL_LINES);
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d c = Eigen::Vector3d::Constant(0.05);
      c(k) = 0.9;
      color(c);
      vertex(p.X_0D.translation());
      vertex(p.X_0D.translation() + p.X_0D.linear().col(k) * p.size(0));
    }
    glEnd();
  }
  glEnable(GL_DEPTH_TEST);
}

// The model's text primitives and the world axes' names, at their projected points (those behind
// the camera are left out).
std::vector<Label> frame_labels(const Renderer& r, const Camera& camera, const FrameContent& content,
                                const Grid& g) {
  std::vector<Label> labels;
  auto label = [&](const std::string& text, const Eigen::Vector3d& at, const Eigen::Vector3d& c) {
    if (!text.empty() && depth(camera, at) > 0) labels.push_back({text, r.project(at), c});
  };
  for (const Primitive& p : content.primitives)
    if (p.kind == Primitive::Kind::kText) label(p.text, p.X_0D.translation(), p.color);
  if (g.axes_length > 0)
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d(k) = 1.25 * g.axes_length;
      label(std::string(1, char('x' + k)) + "0", d, kAxisLabelColor);
    }
  return labels;
}

// What GL drew, to RGB rows top to bottom (GL's are bottom-up) in m.rgb_out, averaging s x s samples
// per pixel.
void to_rgb(Impl& m, int width, int height, int s) {
  m.rgb_out.resize(static_cast<size_t>(width) * height * 3);
  const size_t stride = static_cast<size_t>(width) * s * 4;
  for (int y = 0; y < height; ++y) {
    uint8_t* dst = m.rgb_out.data() + static_cast<size_t>(y) * width * 3;
    const uint8_t* row = m.rgba.data() + static_cast<size_t>(height - 1 - y) * s * stride;
    if (s == 1) {
      for (int x = 0; x < width; ++x) {
        dst[3 * x] = row[4 * x];
        dst[3 * x + 1] = row[4 * x + 1];
        dst[3 * x + 2] = row[4 * x + 2];
      }
      continue;
    }
    const uint8_t* row2 = row + stride;
    for (int x = 0; x < width; ++x) {
      const uint8_t *a = row + 8 * x, *b = row2 + 8 * x;
      for (int c = 0; c < 3; ++c)
        dst[3 * x + c] = static_cast<uint8_t>((a[c] + a[4 + c] + b[c] + b[4 + c] + 2) >> 2);
    }
  }
}

class OsmesaRenderer final : public Renderer {
 public:
  OsmesaRenderer(int width, int height);
  ~OsmesaRenderer() override;
  void draw(const FrameContent& content) override;
  void read_rgb(std::vector<uint8_t>& out) const override;

 private:
  std::unique_ptr<Impl> impl_ = std::make_unique<Impl>();
};

OsmesaRenderer::OsmesaRenderer(int width, int height) : Renderer(width, height) {
  impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!impl_->ctx) throw std::runtime_error("OSMesa could not create a rendering context");
  impl_->bind(width, height);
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
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_NORMALIZE);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  // The key light (positioned in frame 0 each frame), a weak fill from the camera, and ambient.
  glEnable(GL_LIGHT0);
  glEnable(GL_LIGHT1);
  const GLfloat none[] = {0, 0, 0, 1}, key[] = {0.72f, 0.72f, 0.7f, 1}, fill[] = {0.18f, 0.18f, 0.2f, 1};
  const GLfloat ambient[] = {0.36f, 0.36f, 0.38f, 1}, specular[] = {0.35f, 0.35f, 0.35f, 1};
  glLightfv(GL_LIGHT0, GL_AMBIENT, none);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, key);
  glLightfv(GL_LIGHT0, GL_SPECULAR, specular);
  glLightfv(GL_LIGHT1, GL_AMBIENT, none);
  glLightfv(GL_LIGHT1, GL_DIFFUSE, fill);
  glLightfv(GL_LIGHT1, GL_SPECULAR, none);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);  // Our meshes have outward normals.
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, specular);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 40);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
}

OsmesaRenderer::~OsmesaRenderer() {
  if (!impl_->ctx) return;
  for (GLuint id : {impl_->cylinder, impl_->sphere, impl_->cube, impl_->cone}) glDeleteLists(id, 1);
  OSMesaDestroyContext(impl_->ctx);
}

void OsmesaRenderer::draw(const FrameContent& content) {
  Impl& m = *impl_;
  // Buffer pixels per frame pixel (frames beyond 4K are drawn once per pixel: memory and GL limits).
  const int s = content.antialias && width_ * kSupersample <= kMaxSupersampled &&
                        height_ * kSupersample <= kMaxSupersampled
                    ? kSupersample
                    : 1;
  m.bind(width_ * s, height_ * s);
  glViewport(0, 0, width_ * s, height_ * s);
  // Lines are not smoothed by GL: supersampling anti-aliases them with everything else, and without
  // it no edge is blended (every pixel is one surface's colour).
  glClearColor(kBackground.x(), kBackground.y(), kBackground.z(), 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  set_view(camera_, double(width_) / height_);

  // 1 The ground: the shadow, then the grid lines over it.
  draw_ground(m, content, grid_, s);
  // 2 The world marks, the model's solids, lines and points, the body axes over everything.
  draw_world_marks(content, grid_, s);
  draw_solids(m, content);
  draw_lines_and_points(content, s);
  draw_body_axes(content, s);
  glFinish();

  // Labels for step 3, while the camera is at hand.
  const std::vector<Label> labels = frame_labels(*this, camera_, content, grid_);
  to_rgb(m, width_, height_, s);

  // 3 The screen-space part, at the frame's own resolution: labels, then the panel over them.
  Canvas canvas(m.rgb_out.data(), width_, height_);
  draw_labels(canvas, labels);
  panel_ = draw_panel(canvas, content, width_, height_);
}

void OsmesaRenderer::read_rgb(std::vector<uint8_t>& out) const { out = impl_->rgb_out; }

}  // namespace
}  // namespace hummingbird

// The module's entry points. C++ types cross here: the module is built with the program, from the
// same sources. Its version is a data symbol that load_renderer() reads from the file before loading
// it; hb_render_module_create is found with dlsym once the file is loaded.
extern "C" __attribute__((visibility("default"))) const char hb_render_module_abi[] =
    "hummingbird " HB_VERSION;
extern "C" __attribute__((visibility("default"))) hummingbird::Renderer* hb_render_module_create(
    int width, int height, char* error, unsigned long error_size) {
  try {
    return new hummingbird::OsmesaRenderer(width, height);
  } catch (const std::exception& e) {
    std::snprintf(error, error_size, "%s", e.what());
    return nullptr;
  }
}
