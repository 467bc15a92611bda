// Format dispatch, file reading, atomic writing and the helpers shared by the per-format files.
#include "wiresculpt/mesh/io.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <system_error>

#include "wiresculpt/core/error.h"
#include "wiresculpt/mesh/io_formats.h"

namespace ws {

namespace io_detail {

void ReadContext::fail(std::string problem) const { throw InputError(name, std::move(problem)); }

void ReadContext::fail_at_line(std::uint64_t line, std::string problem) const {
  FileLocation where;
  where.line = line;
  throw InputError(name, std::move(problem), where);
}

void ReadContext::fail_at_byte(std::uint64_t offset, std::string problem) const {
  FileLocation where;
  where.byte_offset = offset;
  throw InputError(name, std::move(problem), where);
}

void ReadContext::check_face_budget(std::uint64_t triangles, FileLocation where) const {
  const std::uint64_t limit =
      std::min<std::uint64_t>(options.max_faces, std::uint64_t(std::numeric_limits<int>::max()));
  if (triangles > limit) {
    throw InputError(name,
                     "more than " + std::to_string(limit) +
                         " triangles (ReadOptions::max_faces); the file has at least " +
                         std::to_string(triangles),
                     where);
  }
}

TriMesh MeshBuilder::to_mesh() const {
  TriMesh mesh;
  const Eigen::Index nv = static_cast<Eigen::Index>(num_vertices());
  mesh.V.resize(nv, 3);
  for (Eigen::Index i = 0; i < nv; ++i) {
    for (int k = 0; k < 3; ++k) mesh.V(i, k) = xyz[3 * std::size_t(i) + std::size_t(k)];
  }
  mesh.F.resize(static_cast<Eigen::Index>(tri.size()), 3);
  for (std::size_t f = 0; f < tri.size(); ++f) {
    for (int k = 0; k < 3; ++k) mesh.F(Eigen::Index(f), k) = tri[f][std::size_t(k)];
  }
  return mesh;
}

namespace {

// Ear clipping of a non-convex planar polygon, in the plane of its Newell normal. Returns false
// (nothing added) when the polygon is degenerate or no ear can be found (self-intersecting).
bool add_ear_clipped(const int* corners, std::size_t count, MeshBuilder& out) {
  auto pos = [&](int v) {
    const std::size_t i = static_cast<std::size_t>(v) * 3;
    return Vec3(out.xyz[i], out.xyz[i + 1], out.xyz[i + 2]);
  };
  Vec3 n = Vec3::Zero();
  for (std::size_t k = 0; k < count; ++k) {
    const Vec3 a = pos(corners[k]), b = pos(corners[(k + 1) % count]);
    n += Vec3((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
              (a.x() - b.x()) * (a.y() + b.y()));
  }
  if (!(n.norm() > 0.0)) return false;
  n.normalize();
  const Vec3 u = n.unitOrthogonal(), w = n.cross(u);
  std::vector<Eigen::Vector2d> p(count);
  for (std::size_t k = 0; k < count; ++k) p[k] = {pos(corners[k]).dot(u), pos(corners[k]).dot(w)};
  auto cross = [&](std::size_t a, std::size_t b, std::size_t c) {
    return (p[b] - p[a]).x() * (p[c] - p[a]).y() - (p[b] - p[a]).y() * (p[c] - p[a]).x();
  };
  std::vector<std::size_t> ring(count);
  for (std::size_t k = 0; k < count; ++k) ring[k] = k;
  std::vector<std::array<int, 3>> tris;
  while (ring.size() > 3) {
    bool clipped = false;
    for (std::size_t i = 0; i < ring.size() && !clipped; ++i) {
      const std::size_t a = ring[(i + ring.size() - 1) % ring.size()], b = ring[i],
                        c = ring[(i + 1) % ring.size()];
      if (cross(a, b, c) <= 0.0) continue;  // reflex (the Newell normal makes the polygon CCW)
      bool empty = true;
      for (std::size_t q : ring) {
        if (q == a || q == b || q == c) continue;
        if (cross(a, b, q) >= 0.0 && cross(b, c, q) >= 0.0 && cross(c, a, q) >= 0.0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      tris.push_back({corners[a], corners[b], corners[c]});
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) return false;
  }
  tris.push_back({corners[ring[0]], corners[ring[1]], corners[ring[2]]});
  out.tri.insert(out.tri.end(), tris.begin(), tris.end());
  return true;
}

}  // namespace

void add_fan(const int* corners, std::size_t count, MeshBuilder& out) {
  // A fan is right for convex polygons (most quads); a concave one (an L-shaped face) is ear
  // clipped when its vertices are known already, so no triangle lies outside the polygon.
  if (count > 3) {
    bool known = true;
    for (std::size_t k = 0; k < count && known; ++k)
      known = corners[k] >= 0 && static_cast<std::size_t>(corners[k]) < out.num_vertices();
    if (known) {
      // Convex when every corner turns the same way about the fan's first triangle normal.
      auto pos = [&](int v) {
        const std::size_t i = static_cast<std::size_t>(v) * 3;
        return Vec3(out.xyz[i], out.xyz[i + 1], out.xyz[i + 2]);
      };
      Vec3 n = Vec3::Zero();
      for (std::size_t k = 1; k + 1 < count; ++k)
        n += (pos(corners[k]) - pos(corners[0])).cross(pos(corners[k + 1]) - pos(corners[0]));
      bool convex = true;
      for (std::size_t k = 0; k < count && convex; ++k) {
        const Vec3 a = pos(corners[k]), b = pos(corners[(k + 1) % count]),
                   c = pos(corners[(k + 2) % count]);
        convex = (b - a).cross(c - b).dot(n) >= 0.0;
      }
      if (!convex && add_ear_clipped(corners, count, out)) return;
    }
  }
  for (std::size_t k = 1; k + 1 < count; ++k)
    out.tri.push_back({corners[0], corners[k], corners[k + 1]});
}

bool LineReader::next(std::string_view& line) {
  if (pos_ >= data_.size()) return false;
  const std::size_t start = pos_;
  std::size_t end = start;
  while (end < data_.size() && data_[end] != '\n' && data_[end] != '\r') ++end;
  line = data_.substr(start, end - start);
  if (end < data_.size()) {
    pos_ = end + ((data_[end] == '\r' && end + 1 < data_.size() && data_[end + 1] == '\n') ? 2 : 1);
  } else {
    pos_ = end;
  }
  ++next_line_;
  return true;
}

bool TokenReader::next(std::string_view& token, char comment) {
  // Line ends are counted only once a token follows them, so that at the end of the data line()
  // is still the last line that held something.
  std::uint64_t newlines = 0;
  for (;;) {
    while (pos_ < data_.size() && is_space(data_[pos_])) {
      // "\r\n" counts once; a lone "\r" ends a line too.
      if (data_[pos_] == '\n' ||
          (data_[pos_] == '\r' && (pos_ + 1 >= data_.size() || data_[pos_ + 1] != '\n'))) {
        ++newlines;
      }
      ++pos_;
    }
    if (pos_ >= data_.size()) return false;
    if (comment != '\0' && data_[pos_] == comment) {
      while (pos_ < data_.size() && data_[pos_] != '\n' && data_[pos_] != '\r') ++pos_;
      continue;
    }
    break;
  }
  line_ += newlines;
  const std::size_t start = pos_;
  while (pos_ < data_.size() && !is_space(data_[pos_])) ++pos_;
  token = data_.substr(start, pos_ - start);
  return true;
}

void split_blanks(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    tokens.push_back(line.substr(start, i - start));
  }
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

bool starts_with_keyword(std::string_view line, std::string_view keyword) {
  return line.size() >= keyword.size() && line.substr(0, keyword.size()) == keyword &&
         (line.size() == keyword.size() || is_space(line[keyword.size()]));
}

bool parse_double(std::string_view token, double& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty() || token.front() == '+') return false;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  // Out-of-range values (1e999) come back as result_out_of_range: they are not finite numbers
  // of the mesh, so report them as infinite rather than unparsable.
  if (ec == std::errc::result_out_of_range && ptr == token.data() + token.size()) {
    out = token.front() == '-' ? -std::numeric_limits<double>::infinity()
                               : std::numeric_limits<double>::infinity();
    // from_chars also reports underflow (1e-999) as out of range: that is a zero.
    const std::size_t e = token.find_first_of("eE");
    if (e != std::string_view::npos && e + 1 < token.size() && token[e + 1] == '-') out = 0.0;
    return true;
  }
  return ec == std::errc() && ptr == token.data() + token.size();
}

bool parse_int64(std::string_view token, std::int64_t& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty() || token.front() == '+') return false;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && ptr == token.data() + token.size();
}

bool parse_uint64(std::string_view token, std::uint64_t& out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty() || token.front() == '+' || token.front() == '-') return false;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && ptr == token.data() + token.size();
}

std::size_t find_binary_byte(std::string_view data) {
  for (std::size_t i = 0; i < data.size(); ++i) {
    const auto c = static_cast<unsigned char>(data[i]);
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\v' && c != '\f') return i;
  }
  return std::string_view::npos;
}

std::string quoted(std::string_view token) {
  std::string out = "'";
  const std::size_t n = std::min<std::size_t>(token.size(), 40);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    out += (c >= 0x20 && c < 0x7f) ? char(c) : '?';
  }
  if (token.size() > n) out += "...";
  return out + "'";
}

float load_f32_le(const char* p) {
  const std::uint32_t bits = load_u32_le(p);
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

void append_u32_le(std::string& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xffu));
}

void append_f32_le(std::string& out, float v) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, 4);
  append_u32_le(out, bits);
}

void append_f64_le(std::string& out, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, 8);
  for (int k = 0; k < 8; ++k) out.push_back(static_cast<char>((bits >> (8 * k)) & 0xffu));
}

void append_number(std::string& out, double v) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, ec == std::errc() ? std::size_t(ptr - buf) : 0);
}

}  // namespace io_detail

namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

MeshFormat format_from_extension(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".obj") return MeshFormat::kObj;
  if (ext == ".ply") return MeshFormat::kPly;
  if (ext == ".stl") return MeshFormat::kStl;
  if (ext == ".off") return MeshFormat::kOff;
  if (ext == ".gltf") return MeshFormat::kGltf;
  if (ext == ".glb") return MeshFormat::kGlb;
  throw InputError(path.string(),
                   (ext.empty() ? std::string("no file extension")
                                : "unknown file extension '" + path.extension().string() + "'") +
                       " (expected .obj, .ply, .stl, .off, .gltf or .glb)");
}

const char* format_name(MeshFormat format) {
  switch (format) {
    case MeshFormat::kObj:
      return "OBJ";
    case MeshFormat::kPly:
      return "PLY";
    case MeshFormat::kStl:
      return "STL";
    case MeshFormat::kOff:
      return "OFF";
    case MeshFormat::kGltf:
      return "glTF";
    case MeshFormat::kGlb:
      return "GLB";
  }
  return "unknown";
}

namespace {

ReadResult read_impl(std::string_view data, MeshFormat format, const std::string& name,
                     const std::filesystem::path& base_dir, const ReadOptions& options,
                     const Progress& progress) {
  if (data.empty()) throw InputError(name, "empty file");
  ReadResult result;
  result.format = format;
  io_detail::ReadContext ctx{data, name, options, base_dir, result.warnings};
  io_detail::MeshBuilder builder;
  progress.report("read", 0.0);
  switch (format) {
    case MeshFormat::kObj:
      io_detail::read_obj(ctx, builder);
      break;
    case MeshFormat::kPly:
      io_detail::read_ply(ctx, builder);
      break;
    case MeshFormat::kStl:
      io_detail::read_stl(ctx, builder);
      break;
    case MeshFormat::kOff:
      io_detail::read_off(ctx, builder);
      break;
    case MeshFormat::kGltf:
      io_detail::read_gltf(ctx, builder, false);
      break;
    case MeshFormat::kGlb:
      io_detail::read_gltf(ctx, builder, true);
      break;
  }
  // The readers check these where they can say where; these checks are the net under them.
  if (builder.tri.empty()) throw InputError(name, "no faces");
  const std::size_t nv = builder.num_vertices();
  for (std::size_t i = 0; i < builder.xyz.size(); ++i) {
    if (!std::isfinite(builder.xyz[i])) {
      throw InputError(name,
                       "vertex " + std::to_string(i / 3) + " has a NaN or infinite coordinate");
    }
  }
  for (const auto& t : builder.tri) {
    for (int v : t) {
      if (v < 0 || std::size_t(v) >= nv) {
        throw InputError(name, "face index " + std::to_string(v) + " out of range (the file has " +
                                   std::to_string(nv) + " vertices)");
      }
    }
  }
  ctx.check_face_budget(builder.tri.size());
  result.mesh = builder.to_mesh();
  result.polygons_read = builder.polygons;
  for (const std::string& w : result.warnings) progress.warn(name + ": " + w);
  progress.report("read", 1.0);
  return result;
}

}  // namespace

ReadResult read_mesh(const std::filesystem::path& path, const ReadOptions& options,
                     const Progress& progress) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw InputError(name, "no such file");
  if (std::filesystem::is_directory(status)) throw InputError(name, "is a directory, not a file");
  // Devices and pipes could stream forever.
  if (!std::filesystem::is_regular_file(status)) throw InputError(name, "is not a regular file");
  const MeshFormat format = format_from_extension(path);

  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw InputError(name,
                     std::string("cannot open: ") + (err ? std::strerror(err) : "unreadable"));
  }
  std::string data;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) data.reserve(static_cast<std::size_t>(size));
  char buf[1 << 16];
  while (in.read(buf, sizeof(buf)) || in.gcount() > 0) {
    data.append(buf, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw InputError(name, "read error");
  return read_impl(data, format, name, path.parent_path().empty() ? "." : path.parent_path(),
                   options, progress);
}

ReadResult read_mesh_from_memory(std::span<const std::byte> data, MeshFormat format,
                                 const std::string& name, const ReadOptions& options,
                                 const Progress& progress) {
  const std::string_view text(reinterpret_cast<const char*>(data.data()), data.size());
  return read_impl(text, format, name, {}, options, progress);
}

void write_obj(const std::filesystem::path& path, const TriMesh& mesh) {
  write_file_atomically(path, io_detail::obj_contents(mesh));
}

void write_off(const std::filesystem::path& path, const TriMesh& mesh) {
  write_file_atomically(path, io_detail::off_contents(mesh));
}

void write_stl(const std::filesystem::path& path, const TriMesh& mesh, bool binary) {
  write_file_atomically(path, io_detail::stl_contents(mesh, binary));
}

void write_ply(const std::filesystem::path& path, const TriMesh& mesh, bool binary,
               const Eigen::MatrixX3d& vertex_colors) {
  if (vertex_colors.rows() != 0 && vertex_colors.rows() != mesh.V.rows()) {
    throw OptionError("write_ply: " + std::to_string(vertex_colors.rows()) +
                      " vertex colours for " + std::to_string(mesh.V.rows()) + " vertices");
  }
  write_file_atomically(path, io_detail::ply_contents(mesh, binary, vertex_colors));
}

}  // namespace ws
