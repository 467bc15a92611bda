// glTF 2.0 (.gltf JSON with external or data-URI buffers) and GLB, parsed by tinygltf.
//
// Every triangle primitive (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN) of the default scene is
// read, in node order, with the node's world transform (matrix, or T * R * S, composed from the
// root down) applied to its positions; each primitive instance appends its own vertices.
// Points and lines are skipped with a warning. Where a transform mirrors (negative determinant)
// the triangles are flipped, as the glTF specification asks, so they stay counter-clockwise.
// Accessors are read by hand with bounds checks (any component type, normalised or not, any byte
// stride); images are never decoded.
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <climits>
#include <cmath>
#include <cstring>
#include <fstream>

#include "wiresculpt/mesh/io_formats.h"

namespace ws::io_detail {

namespace {

constexpr int kMaxJsonDepth = 64;
constexpr std::uint64_t kMaxExternalFileBytes = std::uint64_t(1) << 31;

// Refuses JSON nested deeper than kMaxJsonDepth: the parsers recurse per level, and a hostile
// "[[[[..." would otherwise exhaust the stack.
void check_json_depth(const ReadContext& ctx, std::string_view json, std::uint64_t base_offset) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      if (++depth > kMaxJsonDepth) {
        ctx.fail_at_byte(base_offset + i,
                         "JSON nested more than " + std::to_string(kMaxJsonDepth) + " levels deep");
      }
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
}

// File access for external buffers: only regular files below a size limit, only when reading
// from a real file (base_dir set); image files are not read at all since images are not used.
struct FsPolicy {
  bool allow = false;
};

bool is_image_name(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".webp" || ext == ".ktx2" ||
         ext == ".ktx" || ext == ".dds" || ext == ".basis" || ext == ".gif" || ext == ".bmp";
}

bool fs_file_exists(const std::string& path, void* user) {
  const auto* policy = static_cast<const FsPolicy*>(user);
  std::error_code ec;
  return policy->allow && std::filesystem::is_regular_file(path, ec);
}

std::string fs_expand(const std::string& path, void*) { return path; }

bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path,
             void* user) {
  const auto* policy = static_cast<const FsPolicy*>(user);
  std::error_code ec;
  if (!policy->allow || !std::filesystem::is_regular_file(path, ec)) {
    if (err) *err += "external file not available: " + path + "\n";
    return false;
  }
  if (is_image_name(path)) {
    if (err) *err += "image not loaded: " + path + "\n";
    return false;
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxExternalFileBytes) {
    if (err) *err += "external file too large or unreadable: " + path + "\n";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  out->resize(static_cast<std::size_t>(size));
  if (!in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(size))) {
    if (err) *err += "cannot read " + path + "\n";
    return false;
  }
  return true;
}

bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing is not allowed\n";
  return false;
}

bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

std::string one_line(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return std::string(trim(s));
}

int component_count(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    default:
      return 0;
  }
}

int component_bytes(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return 8;
    default:
      return 0;
  }
}

double read_component(const unsigned char* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      std::uint8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? v / 255.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_INT: {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
    default:
      return 0.0;
  }
}

// A bounds-checked view of an accessor's elements.
struct AccessorView {
  const unsigned char* base = nullptr;
  std::size_t count = 0;
  std::size_t stride = 0;
  int components = 0;
  int component_type = 0;
  int component_size = 0;
  bool normalized = false;

  double get(std::size_t i, int c) const {
    return read_component(base + i * stride + std::size_t(c) * std::size_t(component_size),
                          component_type, normalized);
  }
};

AccessorView view_accessor(const ReadContext& ctx, const tinygltf::Model& model, int index,
                           int expected_type, const char* what) {
  const std::string label = std::string(what) + " accessor " + std::to_string(index);
  if (index < 0 || std::size_t(index) >= model.accessors.size())
    ctx.fail(label + " does not exist");
  const tinygltf::Accessor& acc = model.accessors[std::size_t(index)];
  if (acc.sparse.isSparse) ctx.fail(label + " is sparse, which is not supported");
  if (acc.type != expected_type) ctx.fail(label + " has the wrong type");
  AccessorView v;
  v.components = component_count(acc.type);
  v.component_type = acc.componentType;
  v.component_size = component_bytes(acc.componentType);
  v.normalized = acc.normalized;
  v.count = acc.count;
  if (v.component_size == 0) ctx.fail(label + " has an unknown component type");
  if (v.count == 0) return v;
  if (acc.bufferView < 0 || std::size_t(acc.bufferView) >= model.bufferViews.size()) {
    ctx.fail(label + " has no valid buffer view");
  }
  const tinygltf::BufferView& bv = model.bufferViews[std::size_t(acc.bufferView)];
  if (bv.buffer < 0 || std::size_t(bv.buffer) >= model.buffers.size()) {
    ctx.fail(label + ": buffer view " + std::to_string(acc.bufferView) + " has no valid buffer");
  }
  const std::vector<unsigned char>& data = model.buffers[std::size_t(bv.buffer)].data;
  const std::uint64_t element = std::uint64_t(v.components) * std::uint64_t(v.component_size);
  const std::uint64_t stride = bv.byteStride != 0 ? bv.byteStride : element;
  const std::uint64_t size = data.size();
  // Each term is bounded by the buffer size before it is multiplied, so nothing overflows.
  // Checked in steps so that no product can overflow, whatever the JSON says.
  const bool fits =
      stride >= element && bv.byteOffset <= size && bv.byteLength <= size - bv.byteOffset &&
      acc.byteOffset <= bv.byteLength && element <= bv.byteLength - acc.byteOffset &&
      std::uint64_t(v.count - 1) <= (bv.byteLength - acc.byteOffset - element) / stride;
  if (!fits) {
    ctx.fail(label + " reaches outside its buffer (" + std::to_string(v.count) +
             " elements, stride " + std::to_string(stride) + ", buffer of " + std::to_string(size) +
             " bytes)");
  }
  v.base = data.data() + bv.byteOffset + acc.byteOffset;
  v.stride = static_cast<std::size_t>(stride);
  return v;
}

Eigen::Matrix4d local_transform(const tinygltf::Node& node) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (node.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) m(r, c) = node.matrix[std::size_t(4 * c + r)];  // column-major
    }
    return m;
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (node.translation.size() == 3) {
    t.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
  }
  if (node.rotation.size() == 4) {
    // glTF stores quaternions as (x, y, z, w).
    Eigen::Quaterniond q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    if (q.norm() > 0 && std::isfinite(q.norm())) t.rotate(q.normalized());
  }
  if (node.scale.size() == 3) t.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
  return t.matrix();
}

struct GltfState {
  std::uint64_t triangles = 0;
  std::size_t skipped_primitives = 0;
};

void add_primitive(const ReadContext& ctx, const tinygltf::Model& model,
                   const tinygltf::Primitive& prim, const Eigen::Matrix4d& world, GltfState& st,
                   MeshBuilder& out) {
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
      mode != TINYGLTF_MODE_TRIANGLE_FAN) {
    ++st.skipped_primitives;
    return;
  }
  const auto pos_it = prim.attributes.find("POSITION");
  if (pos_it == prim.attributes.end()) {
    ++st.skipped_primitives;
    return;
  }
  const AccessorView pos =
      view_accessor(ctx, model, pos_it->second, TINYGLTF_TYPE_VEC3, "POSITION");

  // Corner list: the indices, or 0..count-1 for a non-indexed primitive.
  std::size_t num_corners = pos.count;
  AccessorView idx;
  const bool indexed = prim.indices >= 0;
  if (indexed) {
    idx = view_accessor(ctx, model, prim.indices, TINYGLTF_TYPE_SCALAR, "index");
    num_corners = idx.count;
  }
  auto corner = [&](std::size_t i) -> int {
    if (!indexed) return static_cast<int>(i);
    const double v = idx.get(i, 0);
    if (!(v >= 0) || v >= double(pos.count) || v != std::floor(v)) {
      ctx.fail("index " + number_text(v) + " of accessor " + std::to_string(prim.indices) +
               " out of range (" + std::to_string(pos.count) + " vertices)");
    }
    return static_cast<int>(v);
  };

  std::uint64_t new_triangles = 0;
  if (mode == TINYGLTF_MODE_TRIANGLES)
    new_triangles = num_corners / 3;
  else if (num_corners >= 3)
    new_triangles = num_corners - 2;
  ctx.check_face_budget(st.triangles + new_triangles);
  const std::uint64_t vertex_limit = std::min<std::uint64_t>(
      std::uint64_t(INT_MAX), 3 * std::min<std::uint64_t>(ctx.options.max_faces, INT_MAX) + 3);
  if (out.num_vertices() + pos.count > vertex_limit) {
    ctx.fail("more than " + std::to_string(vertex_limit) +
             " vertices (3 x ReadOptions::max_faces)");
  }
  if (mode == TINYGLTF_MODE_TRIANGLES && num_corners % 3 != 0) {
    ctx.warn("a TRIANGLES primitive has " + std::to_string(num_corners) +
             " indices, not a multiple of 3; the last are ignored");
  }

  const int first = static_cast<int>(out.num_vertices());
  out.xyz.reserve(out.xyz.size() + 3 * pos.count);
  for (std::size_t i = 0; i < pos.count; ++i) {
    const Eigen::Vector4d p(pos.get(i, 0), pos.get(i, 1), pos.get(i, 2), 1.0);
    const Eigen::Vector4d q = world * p;
    if (!q.head<3>().allFinite()) {
      ctx.fail("POSITION accessor " + std::to_string(pos_it->second) + " element " +
               std::to_string(i) + " is NaN or infinite (after the node transform)");
    }
    out.add_vertex(q[0], q[1], q[2]);
  }
  const bool mirrored = world.topLeftCorner<3, 3>().determinant() < 0;
  auto emit = [&](int a, int b, int c, bool skip_degenerate) {
    if (skip_degenerate && (a == b || b == c || a == c)) return;
    if (mirrored) std::swap(b, c);
    out.tri.push_back({first + a, first + b, first + c});
    ++out.polygons;
    ++st.triangles;
  };
  out.tri.reserve(out.tri.size() + new_triangles);
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    for (std::size_t t = 0; t + 2 < num_corners; t += 3)
      emit(corner(t), corner(t + 1), corner(t + 2), false);
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    // Triangle i is (v_i, v_{i+1+i%2}, v_{i+2-i%2}): every second one reversed (glTF 2.0 §3.7.2.1).
    for (std::size_t i = 0; i + 2 < num_corners; ++i) {
      const std::size_t odd = i % 2;
      emit(corner(i), corner(i + 1 + odd), corner(i + 2 - odd), true);
    }
  } else {
    // Triangle i is (v_{i+1}, v_{i+2}, v_0).
    for (std::size_t i = 0; i + 2 < num_corners; ++i)
      emit(corner(i + 1), corner(i + 2), corner(0), true);
  }
}

// The container before tinygltf sees it: GLB's header and JSON chunk, or a JSON object, and
// the JSON's nesting depth.
void check_container(const ReadContext& ctx, bool binary) {
  const std::string_view d = ctx.data;
  if (d.size() > std::size_t(UINT_MAX)) ctx.fail("file too large for glTF (4 GB or more)");
  if (binary) {
    if (d.size() < 4 || d.substr(0, 4) != "glTF")
      ctx.fail("content does not look like GLB (no glTF magic)");
    if (d.size() < 20) ctx.fail_at_byte(d.size(), "truncated GLB header");
    if (load_u32_le(d.data() + 4) != 2) ctx.fail_at_byte(4, "unsupported GLB version");
    const std::uint64_t length = load_u32_le(d.data() + 8);
    if (length > d.size()) {
      ctx.fail_at_byte(d.size(), "truncated GLB: the header says " + std::to_string(length) +
                                     " bytes, the file has " + std::to_string(d.size()));
    }
    const std::uint64_t json_length = load_u32_le(d.data() + 12);
    if (20 + json_length > length) {
      ctx.fail_at_byte(12, "truncated GLB: the JSON chunk runs past the end of the file");
    }
    if (load_u32_le(d.data() + 16) != 0x4E4F534Au)
      ctx.fail_at_byte(16, "GLB: first chunk is not JSON");
    check_json_depth(ctx, d.substr(20, static_cast<std::size_t>(json_length)), 20);
  } else {
    std::size_t i = 0;
    if (d.substr(0, 3) == "\xEF\xBB\xBF") i = 3;  // UTF-8 byte order mark
    while (i < d.size() && is_space(d[i])) ++i;
    if (i >= d.size() || d[i] != '{')
      ctx.fail("content does not look like glTF (not a JSON object)");
    check_json_depth(ctx, d, 0);
  }
}

// Roots: the default scene (scene 0 when none is set), or every node no other node names as a
// child when the file has no scenes.
std::vector<int> root_nodes(const ReadContext& ctx, const tinygltf::Model& model) {
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    std::size_t s = 0;
    if (model.defaultScene >= 0 && std::size_t(model.defaultScene) < model.scenes.size()) {
      s = std::size_t(model.defaultScene);
    } else if (model.defaultScene >= 0) {
      ctx.warn("default scene " + std::to_string(model.defaultScene) +
               " does not exist; scene 0 read");
    }
    roots = model.scenes[s].nodes;
  } else {
    std::vector<char> is_child(model.nodes.size(), 0);
    for (const auto& node : model.nodes) {
      for (int c : node.children) {
        if (c >= 0 && std::size_t(c) < model.nodes.size()) is_child[std::size_t(c)] = 1;
      }
    }
    for (std::size_t n = 0; n < model.nodes.size(); ++n) {
      if (!is_child[n]) roots.push_back(static_cast<int>(n));
    }
  }

  return roots;
}

// Depth-first in document order, parents before children, adding every mesh's primitives in
// world coordinates; a node met twice (the hierarchy must be a forest) is skipped, which also
// stops cycles.
void add_nodes(const ReadContext& ctx, const tinygltf::Model& model, const std::vector<int>& roots,
               MeshBuilder& out) {
  GltfState st;
  std::vector<char> visited(model.nodes.size(), 0);
  std::size_t repeated_nodes = 0;
  std::vector<std::pair<int, Eigen::Matrix4d>> stack;
  for (auto r = roots.rbegin(); r != roots.rend(); ++r)
    stack.emplace_back(*r, Eigen::Matrix4d::Identity());
  while (!stack.empty()) {
    const auto [n, parent] = stack.back();
    stack.pop_back();
    if (n < 0 || std::size_t(n) >= model.nodes.size())
      ctx.fail("node " + std::to_string(n) + " does not exist");
    if (visited[std::size_t(n)]) {
      ++repeated_nodes;
      continue;
    }
    visited[std::size_t(n)] = 1;
    const tinygltf::Node& node = model.nodes[std::size_t(n)];
    const Eigen::Matrix4d world = parent * local_transform(node);
    if (!world.allFinite())
      ctx.fail("node " + std::to_string(n) + " has a NaN or infinite transform");
    if (node.mesh >= 0) {
      if (std::size_t(node.mesh) >= model.meshes.size()) {
        ctx.fail("node " + std::to_string(n) + " refers to mesh " + std::to_string(node.mesh) +
                 ", which does not exist");
      }
      for (const auto& prim : model.meshes[std::size_t(node.mesh)].primitives) {
        add_primitive(ctx, model, prim, world, st, out);
      }
    }
    for (auto c = node.children.rbegin(); c != node.children.rend(); ++c)
      stack.emplace_back(*c, world);
  }
  if (st.skipped_primitives > 0) {
    ctx.warn(std::to_string(st.skipped_primitives) +
             " glTF primitives skipped (points, lines or no POSITION)");
  }
  if (repeated_nodes > 0) {
    ctx.warn(std::to_string(repeated_nodes) + " glTF nodes reached twice in the hierarchy skipped");
  }
}

}  // namespace

void read_gltf(const ReadContext& ctx, MeshBuilder& out, bool binary) {
  check_container(ctx, binary);
  const std::string_view d = ctx.data;
  tinygltf::TinyGLTF loader;
  FsPolicy policy{!ctx.base_dir.empty()};
  loader.SetFsCallbacks({&fs_file_exists, &fs_expand, &fs_read, &fs_write, &policy});
  loader.SetImageLoader(&skip_image, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const std::string base = ctx.base_dir.string();
  const bool ok =
      binary ? loader.LoadBinaryFromMemory(&model, &err, &warn,
                                           reinterpret_cast<const unsigned char*>(d.data()),
                                           static_cast<unsigned int>(d.size()), base)
             : loader.LoadASCIIFromString(&model, &err, &warn, d.data(),
                                          static_cast<unsigned int>(d.size()), base);
  if (!ok) ctx.fail("cannot load glTF: " + one_line(err.empty() ? warn : err));
  add_nodes(ctx, model, root_nodes(ctx, model), out);
}

}  // namespace ws::io_detail
