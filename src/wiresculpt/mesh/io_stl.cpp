// STL, ASCII and binary. STL stores every triangle with its own three corners; the reader makes
// corners with equal coordinates one vertex (about a sixth of the corners for a closed
// mesh), so the mesh comes out indexed and repair welds only what is near but not equal.
//
// Binary or ASCII is decided by content, not by the leading "solid": many binary exporters begin
// their 80-byte header with "solid" too. A file whose size is exactly 84 + 50 n bytes, n being
// the triangle count at byte 80, is binary; otherwise a file starting with "solid", holding only
// text and containing "facet" or "endsolid" is ASCII; other text is refused as not STL, and
// anything else is taken as binary and checked against that size (truncated: byte offset).
#include <array>
#include <cmath>
#include <limits>

#include "wiresculpt/core/triple_map.h"
#include "wiresculpt/mesh/io_formats.h"

namespace ws::io_detail {

namespace {

// The vertex of each corner: a corner whose coordinates equal an earlier one's is that vertex
// again.
class Corners {
 public:
  Corners(MeshBuilder& out, std::size_t expected) : out_(out), index_(expected) {}
  int add(double x, double y, double z) {
    const auto [vertex, added] =
        index_.emplace(coordinate_key(x, y, z), static_cast<int>(out_.num_vertices()));
    if (added) out_.add_vertex(x, y, z);
    return *vertex;
  }

 private:
  MeshBuilder& out_;
  TripleMap index_;
};

constexpr std::uint64_t kHeaderBytes = 84;
constexpr std::uint64_t kFacetBytes = 50;

bool starts_with_solid(std::string_view d) {
  std::size_t i = 0;
  while (i < d.size() && is_space(d[i])) ++i;
  return d.substr(i, 5) == "solid";
}

void read_binary(const ReadContext& ctx, MeshBuilder& out) {
  const std::string_view d = ctx.data;
  if (d.size() < kHeaderBytes) {
    ctx.fail_at_byte(d.size(), "truncated binary STL: " + std::to_string(d.size()) +
                                   " bytes, shorter than the 84-byte header");
  }
  const std::uint64_t n = load_u32_le(d.data() + 80);
  const std::uint64_t expected = kHeaderBytes + kFacetBytes * n;
  if (d.size() < expected) {
    const std::uint64_t complete = (d.size() - kHeaderBytes) / kFacetBytes;
    ctx.fail_at_byte(kHeaderBytes + kFacetBytes * complete,
                     "truncated binary STL: the header says " + std::to_string(n) + " triangles (" +
                         std::to_string(expected) + " bytes) but the file has " +
                         std::to_string(d.size()) + " bytes");
  }
  if (d.size() > expected) {
    ctx.warn(std::to_string(d.size() - expected) + " bytes after the last STL triangle ignored");
  }
  FileLocation where;
  where.byte_offset = 80;
  ctx.check_face_budget(n, where);
  if (3 * n > std::uint64_t(std::numeric_limits<int>::max()))
    ctx.fail_at_byte(80, "too many triangles");
  out.xyz.reserve(3 * (n / 2 + 16));  // a closed mesh has about half as many vertices as faces
  out.tri.reserve(n);
  Corners corners(out, n / 2 + 16);
  for (std::uint64_t t = 0; t < n; ++t) {
    const std::uint64_t at = kHeaderBytes + kFacetBytes * t;
    const char* p = d.data() + at + 12;  // skip the stored normal
    std::array<int, 3> v;
    for (int c = 0; c < 3; ++c) {
      const double x = load_f32_le(p), y = load_f32_le(p + 4), z = load_f32_le(p + 8);
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
        ctx.fail_at_byte(at, "triangle " + std::to_string(t) + " has a NaN or infinite coordinate");
      }
      v[c] = corners.add(x, y, z);
      p += 12;
    }
    out.tri.push_back(v);
  }
  out.polygons = n;
}

void read_ascii(const ReadContext& ctx, MeshBuilder& out) {
  TokenReader tokens(ctx.data);
  std::string_view tok;
  auto expect = [&](std::string_view word) {
    if (!tokens.next(tok))
      ctx.fail_at_line(tokens.line(),
                       "unexpected end of file, expected '" + std::string(word) + "'");
    if (tok != word)
      ctx.fail_at_line(tokens.line(), "expected '" + std::string(word) + "', found " + quoted(tok));
  };
  auto number = [&]() {
    if (!tokens.next(tok))
      ctx.fail_at_line(tokens.line(), "unexpected end of file, expected a number");
    double v;
    if (!parse_double(tok, v)) ctx.fail_at_line(tokens.line(), "bad number " + quoted(tok));
    return v;
  };
  std::vector<int> corners;
  Corners vertices(out, 1024);
  std::uint64_t triangles = 0;
  while (tokens.next(tok)) {
    if (tok == "solid" || tok == "endsolid") {
      tokens.skip_line();  // the solid's name
      continue;
    }
    if (tok != "facet") ctx.fail_at_line(tokens.line(), "expected 'facet', found " + quoted(tok));
    expect("normal");
    for (int k = 0; k < 3; ++k) number();
    expect("outer");
    expect("loop");
    corners.clear();
    for (;;) {
      if (!tokens.next(tok))
        ctx.fail_at_line(tokens.line(), "unexpected end of file inside a facet");
      if (tok == "endloop") break;
      if (tok != "vertex")
        ctx.fail_at_line(tokens.line(), "expected 'vertex' or 'endloop', found " + quoted(tok));
      const double x = number(), y = number(), z = number();
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
        ctx.fail_at_line(tokens.line(), "NaN or infinite vertex coordinate");
      }
      if (out.num_vertices() >= std::size_t(std::numeric_limits<int>::max())) {
        ctx.fail_at_line(tokens.line(), "too many vertices");
      }
      corners.push_back(vertices.add(x, y, z));
    }
    const std::uint64_t facet_line = tokens.line();
    if (corners.size() < 3) ctx.fail_at_line(facet_line, "facet with fewer than 3 vertices");
    expect("endfacet");
    triangles += corners.size() - 2;
    FileLocation where;
    where.line = facet_line;
    ctx.check_face_budget(triangles, where);
    add_fan(corners.data(), corners.size(), out);
    ++out.polygons;
  }
}

}  // namespace

void read_stl(const ReadContext& ctx, MeshBuilder& out) {
  const std::string_view d = ctx.data;
  if (d.size() >= kHeaderBytes &&
      kHeaderBytes + kFacetBytes * std::uint64_t(load_u32_le(d.data() + 80)) == d.size()) {
    read_binary(ctx, out);
    return;
  }
  // A binary file can start with "solid" and hold no control byte by chance (a header of text
  // and a count like 0xffffffff); an ASCII file has at least its "endsolid".
  if (starts_with_solid(d) && find_binary_byte(d) == std::string_view::npos &&
      (d.size() < kHeaderBytes || d.find("endsolid") != std::string_view::npos ||
       d.find("facet") != std::string_view::npos)) {
    read_ascii(ctx, out);
    return;
  }
  if (!starts_with_solid(d) && find_binary_byte(d) == std::string_view::npos) {
    ctx.fail("content does not look like STL (text without a 'solid' header)");
  }
  read_binary(ctx, out);
}

namespace {
Eigen::Vector3f face_normal(const TriMesh& mesh, Eigen::Index f) {
  const Vec3 a = mesh.vertex(mesh.F(f, 0));
  const Vec3 n = (mesh.vertex(mesh.F(f, 1)) - a).cross(mesh.vertex(mesh.F(f, 2)) - a);
  const double len = n.norm();
  return len > 0 && std::isfinite(len) ? Eigen::Vector3f((n / len).cast<float>())
                                       : Eigen::Vector3f::Zero();
}
}  // namespace

std::string stl_contents(const TriMesh& mesh, bool binary) {
  std::string out;
  if (binary) {
    // The header must not begin with "solid", or readers that trust it would take the file for
    // ASCII.
    std::string header = "binary STL written by WireSculpt";
    header.resize(80, ' ');
    out = header;
    append_u32_le(out, static_cast<std::uint32_t>(mesh.F.rows()));
    out.reserve(out.size() + 50 * std::size_t(mesh.F.rows()));
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      const Eigen::Vector3f n = face_normal(mesh, f);
      for (int k = 0; k < 3; ++k) append_f32_le(out, n[k]);
      for (int c = 0; c < 3; ++c) {
        for (int k = 0; k < 3; ++k) append_f32_le(out, static_cast<float>(mesh.V(mesh.F(f, c), k)));
      }
      out.push_back('\0');
      out.push_back('\0');
    }
    return out;
  }
  out = "solid wiresculpt\n";
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3f n = face_normal(mesh, f);
    out += "  facet normal";
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_number(out, double(n[k]));
    }
    out += "\n    outer loop\n";
    for (int c = 0; c < 3; ++c) {
      out += "      vertex";
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        append_number(out, mesh.V(mesh.F(f, c), k));
      }
      out += '\n';
    }
    out += "    endloop\n  endfacet\n";
  }
  out += "endsolid wiresculpt\n";
  return out;
}

}  // namespace ws::io_detail
