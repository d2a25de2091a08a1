#include "render/raster.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <mutex>

#include "common/error.h"
#include "common/sanitizers.h"
#include "render/osmesa.h"

#if TOPOMATCH_ASAN
// Mesa and fontconfig (under cairo) keep a few kilobytes of process-wide state
// for good; LeakSanitizer would report it at exit of every program that draws.
extern "C" __attribute__((used, visibility("default"))) const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\nleak:libfontconfig.so\n";
}
#endif

namespace topomatch {

namespace {

// One OSMesa context at a time: Mesa's legacy entry points are not meant to be
// driven from several threads at once, and pictures are not a hot path.
std::mutex& gl_mutex() {
  static std::mutex m;
  return m;
}

struct ContextGuard {
  const OsMesaApi& gl;
  OSMesaContext ctx = nullptr;
  ~ContextGuard() {
    if (!ctx) return;
    gl.OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);  // release the framebuffer before the context
    gl.OSMesaDestroyContext(ctx);
  }
};

std::vector<Vec3> vertex_normals(const TriMesh& mesh) {
  std::vector<Vec3> n(mesh.vertex_count(), Vec3{0, 0, 0});
  for (const Triangle& t : mesh.triangles) {
    const Vec3 fn = cross(mesh.positions[t[1]] - mesh.positions[t[0]], mesh.positions[t[2]] - mesh.positions[t[0]]);
    for (std::uint32_t v : t) n[v] = n[v] + fn;  // area-weighted
  }
  for (Vec3& v : n) {
    const double len = norm(v);
    v = len > 0 ? v * (1.0 / len) : Vec3{0, 0, 1};
  }
  return n;
}

// Orthographic projection: eye x, y are model offsets from the sphere centre
// along right and up, eye z along toward_viewer (in [-radius, radius]).
void set_camera(const OsMesaApi& gl, const Camera& camera) {
  const double half_w = camera.width / 2.0 / camera.pixels_per_unit;
  const double half_h = camera.height / 2.0 / camera.pixels_per_unit;
  gl.glMatrixMode(GL_PROJECTION);
  gl.glLoadIdentity();
  gl.glOrtho(-half_w, half_w, -half_h, half_h, -1.05 * camera.radius, 1.05 * camera.radius);

  gl.glMatrixMode(GL_MODELVIEW);
  gl.glLoadIdentity();
}

// The light, set in eye space: from the upper left, slightly in front.
void set_light(const OsMesaApi& gl) {
  const GLfloat light_dir[4] = {-0.35f, 0.45f, 0.82f, 0.0f};
  const GLfloat ambient[4] = {0.32f, 0.32f, 0.32f, 1.0f};
  const GLfloat diffuse[4] = {0.72f, 0.72f, 0.72f, 1.0f};
  const GLfloat none[4] = {0, 0, 0, 1};
  gl.glLightfv(GL_LIGHT0, GL_POSITION, light_dir);
  gl.glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
  gl.glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  gl.glLightfv(GL_LIGHT0, GL_SPECULAR, none);
  gl.glLightModelfv(GL_LIGHT_MODEL_AMBIENT, none);
  // Orientation is not relied on (mesh.h): light both sides.
  gl.glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  gl.glEnable(GL_LIGHT0);
  gl.glEnable(GL_NORMALIZE);
  gl.glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  gl.glEnable(GL_COLOR_MATERIAL);
}

void load_view(const OsMesaApi& gl, const Camera& camera) {
  const Vec3& r = camera.right;
  const Vec3& u = camera.up;
  const Vec3& t = camera.toward_viewer;
  const Vec3& c = camera.center;
  const GLdouble view[16] = {r[0], u[0], t[0], 0, r[1],       u[1],       t[1],       0,
                             r[2], u[2], t[2], 0, -dot(r, c), -dot(u, c), -dot(t, c), 1};
  gl.glLoadMatrixd(view);
}

// The triangles with their colours (per vertex, per triangle or one) and
// smooth normals.
void draw_triangles(const OsMesaApi& gl, const TriMesh& mesh, const MeshPaint& paint, const RenderOptions& options) {
  const std::vector<Vec3> normals = vertex_normals(mesh);
  gl.glBegin(GL_TRIANGLES);
  if (paint.vertex_colors.empty() && paint.triangle_colors.empty()) {
    gl.glColor3d(options.surface_color.r, options.surface_color.g, options.surface_color.b);
  }
  for (std::size_t i = 0; i < mesh.triangle_count(); ++i) {
    if (!paint.triangle_colors.empty()) {
      const Color& col = paint.triangle_colors[i];
      gl.glColor3d(col.r, col.g, col.b);
    }
    for (std::uint32_t v : mesh.triangles[i]) {
      if (!paint.vertex_colors.empty()) {
        const Color& col = paint.vertex_colors[v];
        gl.glColor3d(col.r, col.g, col.b);
      }
      gl.glNormal3d(normals[v][0], normals[v][1], normals[v][2]);
      gl.glVertex3d(mesh.positions[v][0], mesh.positions[v][1], mesh.positions[v][2]);
    }
  }
  gl.glEnd();
}

void draw_lines(const OsMesaApi& gl, const MeshPaint& paint, const RenderOptions& options, int ss) {
  if (!paint.lines.empty()) {
    gl.glDisable(GL_LIGHTING);
    gl.glLineWidth(static_cast<GLfloat>(std::max(1.0, options.line_width * ss)));
    gl.glColor3d(paint.line_color.r, paint.line_color.g, paint.line_color.b);
    gl.glBegin(GL_LINES);
    for (const auto& seg : paint.lines) {
      gl.glVertex3d(seg[0][0], seg[0][1], seg[0][2]);
      gl.glVertex3d(seg[1][0], seg[1][1], seg[1][2]);
    }
    gl.glEnd();
  }
}

// The ss x ss supersampled buffer averaged down; OSMesa's rows run bottom to top.
Image downsample(const std::vector<std::uint8_t>& buffer, const Camera& camera, int ss) {
  const int W = camera.width * ss, H = camera.height * ss;
  Image image;
  image.width = camera.width;
  image.height = camera.height;
  image.pixels.resize(static_cast<std::size_t>(image.width) * image.height * 4);
  const unsigned area = static_cast<unsigned>(ss * ss);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      unsigned sum[3] = {0, 0, 0};
      for (int dy = 0; dy < ss; ++dy) {
        const int sy = H - 1 - (y * ss + dy);
        const std::uint8_t* row = &buffer[static_cast<std::size_t>(sy) * W * 4];
        for (int dx = 0; dx < ss; ++dx) {
          const std::uint8_t* p = row + static_cast<std::size_t>(x * ss + dx) * 4;
          sum[0] += p[0];
          sum[1] += p[1];
          sum[2] += p[2];
        }
      }
      image.set(
          x, y,
          {static_cast<std::uint8_t>((sum[0] + area / 2) / area), static_cast<std::uint8_t>((sum[1] + area / 2) / area),
           static_cast<std::uint8_t>((sum[2] + area / 2) / area), 255});
    }
  }
  return image;
}

}  // namespace

Image rasterize(const TriMesh& mesh, const MeshPaint& paint, const Camera& camera, const RenderOptions& options) {
  assert(paint.vertex_colors.empty() || paint.vertex_colors.size() == mesh.vertex_count());
  assert(paint.triangle_colors.empty() || paint.triangle_colors.size() == mesh.triangle_count());
  if (options.supersample < 1 || options.supersample > 4) {
    throw InputError("render: supersample must be between 1 and 4");
  }
  // Stay inside OpenGL's largest viewport.
  const int ss = std::max(1, std::min(options.supersample, 16384 / std::max(camera.width, camera.height)));
  const int W = camera.width * ss, H = camera.height * ss;
  std::vector<std::uint8_t> buffer(static_cast<std::size_t>(W) * H * 4);

  const OsMesaApi& gl = osmesa();  // loads libOSMesa on the first picture; InputError if it cannot
  std::lock_guard lock(gl_mutex());
  ContextGuard guard{gl};
  guard.ctx = gl.OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!guard.ctx) throw Error("render: cannot create an OSMesa context");
  if (!gl.OSMesaMakeCurrent(guard.ctx, buffer.data(), GL_UNSIGNED_BYTE, W, H)) {
    throw Error("render: cannot bind the OSMesa buffer");
  }

  gl.glViewport(0, 0, W, H);
  gl.glClearColor(static_cast<GLfloat>(options.background.r), static_cast<GLfloat>(options.background.g),
                  static_cast<GLfloat>(options.background.b), 1.0f);
  gl.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  set_camera(gl, camera);
  if (options.lighting) set_light(gl);
  load_view(gl, camera);

  gl.glEnable(GL_DEPTH_TEST);
  gl.glDepthFunc(GL_LEQUAL);
  gl.glShadeModel(GL_SMOOTH);
  // Push the surface back a little so lines on it win the depth test.
  gl.glEnable(GL_POLYGON_OFFSET_FILL);
  gl.glPolygonOffset(1.5f, 2.0f * static_cast<GLfloat>(ss));
  if (options.lighting) gl.glEnable(GL_LIGHTING);
  draw_triangles(gl, mesh, paint, options);
  draw_lines(gl, paint, options, ss);
  gl.glFinish();
  return downsample(buffer, camera, ss);
}

}  // namespace topomatch
