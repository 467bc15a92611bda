// OpenGL 3.3 core drawing of the viewport (render.h).
#define GL_GLEXT_PROTOTYPES 1
#include "render.h"

#include <GL/glcorearb.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/files.h"
#include "wiresculpt/curve/tube.h"
#include "wiresculpt/route/wire_edit.h"

extern "C" {
int stbi_write_png_to_func(void (*func)(void*, void*, int), void* context, int w, int h, int comp,
                           const void* data, int stride_in_bytes);
}

namespace ws::studio {

namespace {

const char* kMeshVS = R"(#version 330 core
layout(location = 0) in vec3 pos;
layout(location = 1) in vec3 nrm;
uniform mat4 vp;
out vec3 n_w;
out vec3 p_w;
void main() { n_w = nrm; p_w = pos; gl_Position = vp * vec4(pos, 1.0); })";

// A headlight and a fill light, both from the camera side: a shaded model reads at every angle.
const char* kMeshFS = R"(#version 330 core
in vec3 n_w;
in vec3 p_w;
uniform vec3 eye;
uniform vec3 color;
uniform vec3 key_dir;
uniform float specular;
out vec4 frag;
void main() {
  vec3 n = normalize(n_w);
  vec3 v = normalize(eye - p_w);
  if (dot(n, v) < 0.0) n = -n;
  float d = max(dot(n, v), 0.0);
  float k = max(dot(n, normalize(key_dir)), 0.0);
  vec3 h = normalize(v + normalize(key_dir));
  float s = pow(max(dot(n, h), 0.0), 40.0) * specular;
  frag = vec4(color * (0.25 + 0.45 * d + 0.35 * k) + vec3(s), 1.0);
})";

const char* kFlatVS = R"(#version 330 core
layout(location = 0) in vec3 pos;
uniform mat4 vp;
uniform float point_size;
uniform vec3 eye;
uniform float lift;  // moved this far toward the camera: sites show over the tube through them
void main() {
  vec3 p = pos + normalize(eye - pos) * lift;
  gl_Position = vp * vec4(p, 1.0);
  gl_PointSize = point_size;
})";

const char* kFlatFS = R"(#version 330 core
uniform vec3 color;
uniform int round_points;
out vec4 frag;
void main() {
  if (round_points == 1 && length(gl_PointCoord - vec2(0.5)) > 0.5) discard;
  frag = vec4(color, 1.0);
})";

GLuint compile(GLenum type, const char* src) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader: ") + log);
  }
  return s;
}

GLuint program(const char* vs, const char* fs) {
  GLuint p = glCreateProgram();
  GLuint a = compile(GL_VERTEX_SHADER, vs), b = compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, a);
  glAttachShader(p, b);
  glLinkProgram(p);
  glDeleteShader(a);
  glDeleteShader(b);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("shader program does not link");
  return p;
}

// A vertex array of positions (and normals) on the GPU.
struct Buffer {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei count = 0;  // vertices, or indices when ebo
  void release() {
    if (ebo) glDeleteBuffers(1, &ebo);
    if (vbo) glDeleteBuffers(1, &vbo);
    if (vao) glDeleteVertexArrays(1, &vao);
    *this = {};
  }
};

// Area-weighted vertex normals, for shading only.
std::vector<float> interleave_with_normals(const TriMesh& m) {
  std::vector<Eigen::Vector3f> n(m.num_vertices(), Eigen::Vector3f::Zero());
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3f a = m.V.row(m.F(f, 0)).cast<float>(), b = m.V.row(m.F(f, 1)).cast<float>(),
                          c = m.V.row(m.F(f, 2)).cast<float>();
    const Eigen::Vector3f fn = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) n[m.F(f, k)] += fn;
  }
  std::vector<float> out;
  out.reserve(6 * m.num_vertices());
  for (int i = 0; i < m.num_vertices(); ++i) {
    const Eigen::Vector3f nn = n[i].norm() > 0 ? n[i].normalized() : Eigen::Vector3f::UnitZ();
    for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(m.V(i, k)));
    for (int k = 0; k < 3; ++k) out.push_back(nn[k]);
  }
  return out;
}

Buffer upload_mesh(const TriMesh& m) {
  Buffer b;
  const std::vector<float> data = interleave_with_normals(m);
  std::vector<unsigned> idx(m.F.size());
  for (int f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) idx[3 * f + k] = static_cast<unsigned>(m.F(f, k));
  glGenVertexArrays(1, &b.vao);
  glBindVertexArray(b.vao);
  glGenBuffers(1, &b.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
  glBufferData(GL_ARRAY_BUFFER, data.size() * sizeof(float), data.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &b.ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, idx.size() * sizeof(unsigned), idx.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<void*>(3 * sizeof(float)));
  b.count = static_cast<GLsizei>(idx.size());
  glBindVertexArray(0);
  return b;
}

Buffer upload_points(const std::vector<float>& xyz) {
  Buffer b;
  glGenVertexArrays(1, &b.vao);
  glBindVertexArray(b.vao);
  glGenBuffers(1, &b.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
  glBufferData(GL_ARRAY_BUFFER, xyz.size() * sizeof(float), xyz.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  b.count = static_cast<GLsizei>(xyz.size() / 3);
  glBindVertexArray(0);
  return b;
}

void push(std::vector<float>& out, const Vec3& p) {
  out.push_back(static_cast<float>(p.x()));
  out.push_back(static_cast<float>(p.y()));
  out.push_back(static_cast<float>(p.z()));
}

Vec3 surface_position(const TriMesh& m, const SurfacePoint& s) {
  return s.bary[0] * m.vertex(m.F(s.face, 0)) + s.bary[1] * m.vertex(m.F(s.face, 1)) +
         s.bary[2] * m.vertex(m.F(s.face, 2));
}

Eigen::Matrix4f look_at(const Vec3& eye, const Vec3& target, const Vec3& up) {
  const Eigen::Vector3f f = (target - eye).normalized().cast<float>();
  const Eigen::Vector3f s = f.cross(up.cast<float>()).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  const Eigen::Vector3f e = eye.cast<float>();
  m(0, 3) = -s.dot(e);
  m(1, 3) = -u.dot(e);
  m(2, 3) = f.dot(e);
  return m;
}

Eigen::Matrix4f perspective(double fovy, double aspect, double n, double f) {
  const double t = 1.0 / std::tan(fovy / 2.0);
  Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
  m(0, 0) = static_cast<float>(t / aspect);
  m(1, 1) = static_cast<float>(t);
  m(2, 2) = static_cast<float>((f + n) / (n - f));
  m(2, 3) = static_cast<float>(2.0 * f * n / (n - f));
  m(3, 2) = -1.0f;
  return m;
}

}  // namespace

CameraMatrices camera_matrices(const Camera& camera, const SessionSnapshot* snapshot, UpAxis up,
                               int width, int height) {
  // The model's centre and bounding-sphere radius, kept per model (the window's thread only).
  // (Held, so that a later model cannot be taken for it at the same address.)
  static std::shared_ptr<const Model> cached;
  static Vec3 center = Vec3::Zero();
  static double radius = 1.0;
  const Model* model = snapshot ? snapshot->model.get() : nullptr;
  if (model != cached.get()) {
    cached = snapshot ? snapshot->model : nullptr;
    if (model && model->working.mesh.num_vertices() > 0) {
      const View v = make_view(ViewDirection{}, model->working.mesh.V);
      center = v.target;
      radius = v.radius;
    } else {
      center = Vec3::Zero();
      radius = 1.0;
    }
  }
  CameraOptions opt;
  opt.up = up;
  const View v = make_view(camera.direction(), center + camera.pan, radius, opt);
  CameraMatrices m;
  const double dist = v.distance * camera.zoom;
  m.eye = v.target + dist * v.direction;
  m.right = v.right;
  m.up = v.up;
  m.forward_to_eye = v.direction;
  m.radius = radius;
  m.view = look_at(m.eye, v.target, v.up);
  const double aspect = height > 0 ? static_cast<double>(width) / height : 1.0;
  // Fit the bounding sphere in the shorter side of the window.
  double fovy = v.fov;
  if (aspect < 1.0) fovy = 2.0 * std::atan(std::tan(v.fov / 2.0) / aspect);
  const double near_plane = std::max(dist - 2.0 * radius, dist * 0.01);
  m.projection = perspective(fovy, aspect, near_plane, dist + 2.0 * radius);
  return m;
}

struct Renderer::Impl {
  GLuint mesh_prog = 0, flat_prog = 0;
  const Model* model = nullptr;
  const FeatureStage* features = nullptr;
  const EditedCandidate* edited = nullptr;
  const FeatureStage* sites_features = nullptr;
  const EditedCandidate* sites_edited = nullptr;
  double tube_radius = -1.0;
  Buffer model_buf, lines_buf, sites_buf, tube_buf, pieces_buf, tight_buf, contacts_buf;
  std::vector<std::pair<int, int>> piece_ranges;  // per piece from the start: [first, count) of pieces_buf
  Markers markers_seen;
  // What the buffers were made from, held so that its addresses cannot be reused meanwhile.
  std::shared_ptr<const SessionSnapshot> holding;

  void set_mat(GLuint prog, const char* name, const Eigen::Matrix4f& m) {
    glUniformMatrix4fv(glGetUniformLocation(prog, name), 1, GL_FALSE, m.data());
  }
  void set_vec(GLuint prog, const char* name, float r, float g, float b) {
    glUniform3f(glGetUniformLocation(prog, name), r, g, b);
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {
  impl_->mesh_prog = program(kMeshVS, kMeshFS);
  impl_->flat_prog = program(kFlatVS, kFlatFS);
}

Renderer::~Renderer() {
  for (Buffer* b : {&impl_->model_buf, &impl_->lines_buf, &impl_->sites_buf, &impl_->tube_buf,
                    &impl_->pieces_buf, &impl_->tight_buf, &impl_->contacts_buf})
    b->release();
  glDeleteProgram(impl_->mesh_prog);
  glDeleteProgram(impl_->flat_prog);
}

void Renderer::draw(const Published& state, const CameraMatrices& cam, const DrawOptions& o) {
  Impl& d = *impl_;
  const SessionSnapshot* snap = state.snapshot.get();
  const Model* model = snap ? snap->model.get() : nullptr;
  const FeatureStage* features = snap ? snap->features.get() : nullptr;
  const EditedCandidate* edited = snap ? snap->edited.get() : nullptr;
  const double lbar = snap ? snap->mean_edge_length : 1.0;
  const double radius = o.tube_radius > 0 ? o.tube_radius : 0.25 * lbar;

  if (model != d.model) {
    d.model_buf.release();
    d.model = model;
    d.features = nullptr;
    d.edited = nullptr;
    d.sites_features = nullptr;
    d.sites_edited = nullptr;
    if (model) d.model_buf = upload_mesh(model->working.mesh);
  }
  if (model && features != d.features) {
    d.lines_buf.release();
    d.sites_buf.release();
    d.features = features;
    if (features) {
      const TriMesh& m = model->working.mesh;
      std::vector<float> seg, pts;
      for (const FeatureLine& l : features->lines.lines)
        for (std::size_t i = 1; i < l.points.size(); ++i) {
          push(seg, surface_position(m, l.points[i - 1]));
          push(seg, surface_position(m, l.points[i]));
        }
      d.lines_buf = upload_points(seg);
    }
  }
  // The sites: the chosen wire's (with the ones added, without the ones removed), else the
  // landmark set's.
  if (model && (features != d.sites_features || edited != d.sites_edited)) {
    d.sites_buf.release();
    d.sites_features = features;
    d.sites_edited = edited;
    std::vector<float> pts;
    if (edited) {
      for (const WireSite& s : edited->wire.sites)
        if (!s.removed) push(pts, s.landmark.position);
    } else if (features) {
      for (const Landmark& s : features->landmarks.sites) push(pts, s.position);
    }
    d.sites_buf = upload_points(pts);
  }
  if (model && (edited != d.edited || radius != d.tube_radius)) {
    d.tube_buf.release();
    d.pieces_buf.release();
    d.piece_ranges.clear();
    d.edited = edited;
    d.tube_radius = radius;
    if (edited) {
      d.tube_buf = upload_mesh(make_tube(edited->candidate.fit.spline, radius, 12));
      // The path's pieces as lines over the tube, for the highlighted (hovered) piece.
      const FlatWire flat = flatten(edited->wire, model->working.mesh);
      std::vector<float> seg;
      const int n = static_cast<int>(flat.points.rows());
      int current = -1;
      for (int i = 0; i < n; ++i) {
        const int piece = flat.piece_of[i];
        if (piece != current) {
          if (current >= 0) d.piece_ranges.back().second = static_cast<int>(seg.size() / 3) - d.piece_ranges.back().first;
          d.piece_ranges.resize(piece + 1, {static_cast<int>(seg.size() / 3), 0});
          d.piece_ranges[piece].first = static_cast<int>(seg.size() / 3);
          current = piece;
        }
        push(seg, flat.points.row(i).transpose());
        push(seg, flat.points.row((i + 1) % n).transpose());
      }
      if (current >= 0)
        d.piece_ranges.back().second = static_cast<int>(seg.size() / 3) - d.piece_ranges.back().first;
      d.pieces_buf = upload_points(seg);
    }
  }
  if (state.markers.tight_spots != d.markers_seen.tight_spots ||
      state.markers.contacts != d.markers_seen.contacts || !d.tight_buf.vao) {
    d.tight_buf.release();
    d.contacts_buf.release();
    std::vector<float> t, c;
    for (const Vec3& p : state.markers.tight_spots) push(t, p);
    for (const Vec3& p : state.markers.contacts) push(c, p);
    d.tight_buf = upload_points(t);
    d.contacts_buf = upload_points(c);
    d.markers_seen = state.markers;
  }

  d.holding = state.snapshot;

  glEnable(GL_DEPTH_TEST);
  glClearColor(0.18f, 0.19f, 0.22f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (!model) return;
  const Eigen::Matrix4f vp = cam.view_projection();
  glUseProgram(d.mesh_prog);
  d.set_mat(d.mesh_prog, "vp", vp);
  glUniform3f(glGetUniformLocation(d.mesh_prog, "eye"), cam.eye.x(), cam.eye.y(), cam.eye.z());
  // The key light from the upper left of the camera.
  const Eigen::Vector3f kd = (cam.up - cam.right + cam.forward_to_eye).cast<float>();
  glUniform3f(glGetUniformLocation(d.mesh_prog, "key_dir"), kd.x(), kd.y(), kd.z());
  // The model, pushed back a little so lines on it show.
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 1.0f);
  d.set_vec(d.mesh_prog, "color", 0.72f, 0.72f, 0.70f);
  glUniform1f(glGetUniformLocation(d.mesh_prog, "specular"), 0.05f);
  // The working mesh and the tube are closed and outward-oriented: culling their back faces
  // halves what software OpenGL rasterises.
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glBindVertexArray(d.model_buf.vao);
  glDrawElements(GL_TRIANGLES, d.model_buf.count, GL_UNSIGNED_INT, nullptr);
  glDisable(GL_POLYGON_OFFSET_FILL);
  if (o.wire && d.tube_buf.count > 0) {
    d.set_vec(d.mesh_prog, "color", 0.95f, 0.45f, 0.08f);  // the wire: orange copper
    glUniform1f(glGetUniformLocation(d.mesh_prog, "specular"), 0.5f);
    glBindVertexArray(d.tube_buf.vao);
    glDrawElements(GL_TRIANGLES, d.tube_buf.count, GL_UNSIGNED_INT, nullptr);
  }
  glDisable(GL_CULL_FACE);

  glUseProgram(d.flat_prog);
  d.set_mat(d.flat_prog, "vp", vp);
  glUniform3f(glGetUniformLocation(d.flat_prog, "eye"), cam.eye.x(), cam.eye.y(), cam.eye.z());
  glUniform1f(glGetUniformLocation(d.flat_prog, "lift"), 0.0f);
  glUniform1i(glGetUniformLocation(d.flat_prog, "round_points"), 0);
  if (o.feature_lines && d.lines_buf.count > 0) {
    d.set_vec(d.flat_prog, "color", 0.10f, 0.35f, 0.85f);
    glBindVertexArray(d.lines_buf.vao);
    glDrawArrays(GL_LINES, 0, d.lines_buf.count);
  }
  if (o.highlight_piece >= 0 && o.highlight_piece < static_cast<int>(d.piece_ranges.size())) {
    glDisable(GL_DEPTH_TEST);
    d.set_vec(d.flat_prog, "color", 1.0f, 1.0f, 0.3f);
    glBindVertexArray(d.pieces_buf.vao);
    glDrawArrays(GL_LINES, d.piece_ranges[o.highlight_piece].first,
                 d.piece_ranges[o.highlight_piece].second);
    glEnable(GL_DEPTH_TEST);
  }
  glEnable(GL_PROGRAM_POINT_SIZE);
  glUniform1i(glGetUniformLocation(d.flat_prog, "round_points"), 1);
  if (o.sites && d.sites_buf.count > 0) {
    glUniform1f(glGetUniformLocation(d.flat_prog, "point_size"), 9.0f);
    glUniform1f(glGetUniformLocation(d.flat_prog, "lift"), static_cast<float>(2.5 * radius));
    d.set_vec(d.flat_prog, "color", 0.15f, 0.75f, 0.30f);
    glBindVertexArray(d.sites_buf.vao);
    glDrawArrays(GL_POINTS, 0, d.sites_buf.count);
  }
  if (o.markers) {
    glDisable(GL_DEPTH_TEST);
    glUniform1f(glGetUniformLocation(d.flat_prog, "point_size"), 12.0f);
    d.set_vec(d.flat_prog, "color", 0.90f, 0.05f, 0.10f);  // tight spots: red
    glBindVertexArray(d.tight_buf.vao);
    glDrawArrays(GL_POINTS, 0, d.tight_buf.count);
    d.set_vec(d.flat_prog, "color", 0.85f, 0.10f, 0.85f);  // contacts: magenta
    glBindVertexArray(d.contacts_buf.vao);
    glDrawArrays(GL_POINTS, 0, d.contacts_buf.count);
    glEnable(GL_DEPTH_TEST);
  }
  glBindVertexArray(0);
  glUseProgram(0);
}

std::vector<unsigned char> Renderer::read_pixels(int width, int height) {
  std::vector<unsigned char> rows(static_cast<std::size_t>(width) * height * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
  std::vector<unsigned char> flipped(rows.size());
  const std::size_t stride = static_cast<std::size_t>(width) * 3;
  for (int y = 0; y < height; ++y)
    std::copy_n(rows.data() + (height - 1 - y) * stride, stride, flipped.data() + y * stride);
  return flipped;
}

std::optional<Vec3> Renderer::pick(const CameraMatrices& cam, int x0, int width, int height,
                                   double x, double y) {
  const int px = static_cast<int>(x), py = height - 1 - static_cast<int>(y);
  if (px < 0 || py < 0 || px >= width || py >= height) return std::nullopt;
  float depth = 1.0f;
  glReadPixels(x0 + px, py, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &depth);
  if (depth >= 1.0f) return std::nullopt;
  const Eigen::Vector4f ndc((px + 0.5f) / width * 2.0f - 1.0f, (py + 0.5f) / height * 2.0f - 1.0f,
                            depth * 2.0f - 1.0f, 1.0f);
  const Eigen::Vector4f w = cam.view_projection().inverse() * ndc;
  return Vec3(w.x() / w.w(), w.y() / w.w(), w.z() / w.w());
}

void write_png(const std::filesystem::path& file, const std::vector<unsigned char>& rgb,
               int width, int height) {
  std::string bytes;
  stbi_write_png_to_func(
      [](void* ctx, void* data, int size) {
        static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), size);
      },
      &bytes, width, height, 3, rgb.data(), width * 3);
  if (bytes.empty()) throw OutputError(file.string(), "the PNG could not be encoded");
  write_file_atomically(file, bytes);
}

}  // namespace ws::studio
