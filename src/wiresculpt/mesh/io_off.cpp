// OFF (Geomview Object File Format), ASCII. The header keyword may carry the prefixes ST, C and
// N (texture coordinates, colours, normals per vertex), whose extra values are skipped; the
// homogeneous (4OFF), n-dimensional (nOFF) and binary variants are refused. '#' starts a comment
// anywhere. Faces are polygons of any size, optionally followed by a colour, which is ignored.
// One vertex or face per line, as every OFF writer does: that is what lets trailing values be
// told apart from the next record.
#include <cmath>
#include <limits>

#include "wiresculpt/mesh/io_formats.h"

namespace ws::io_detail {

namespace {

// Reads the next line that holds anything but blanks and comments, split into tokens.
bool next_record(LineReader& lines, std::vector<std::string_view>& tokens) {
  std::string_view line;
  while (lines.next(line)) {
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    split_blanks(line, tokens);
    if (!tokens.empty()) return true;
  }
  return false;
}

// True for [ST][C][N]OFF; sets `unsupported` for the 4OFF, nOFF variants.
bool is_off_keyword(std::string_view k, bool& unsupported) {
  unsupported = false;
  if (k.size() < 3 || k.substr(k.size() - 3) != "OFF") return false;
  std::string_view prefix = k.substr(0, k.size() - 3);
  if (prefix.substr(0, 2) == "ST") prefix.remove_prefix(2);
  if (!prefix.empty() && prefix.front() == 'C') prefix.remove_prefix(1);
  if (!prefix.empty() && prefix.front() == 'N') prefix.remove_prefix(1);
  if (!prefix.empty() && (prefix.front() == '4' || prefix.front() == 'n')) {
    unsupported = true;
    return true;
  }
  return prefix.empty();
}

}  // namespace

namespace {

struct OffCounts {
  std::uint64_t vertices = 0, faces = 0;
};

// The OFF keyword and the counts line, checked against what the rest of the file can hold.
OffCounts read_off_header(const ReadContext& ctx, LineReader& lines) {
  if (const std::size_t bad = find_binary_byte(ctx.data); bad != std::string_view::npos) {
    ctx.fail_at_byte(bad, "content does not look like OFF text (binary data)");
  }
  std::vector<std::string_view> tok;
  if (!next_record(lines, tok)) ctx.fail("content does not look like OFF (no OFF header)");
  bool unsupported = false;
  if (!is_off_keyword(tok[0], unsupported)) {
    ctx.fail_at_line(lines.line_number(), "content does not look like OFF (no OFF header, found " +
                                              quoted(tok[0]) + ")");
  }
  if (unsupported) {
    ctx.fail_at_line(lines.line_number(), "unsupported OFF variant " + quoted(tok[0]));
  }
  std::size_t first = 1;
  if (tok.size() > 1 && tok[1] == "BINARY") {
    ctx.fail_at_line(lines.line_number(), "binary OFF is not supported");
  }
  if (tok.size() == 1) {  // counts on a line of their own
    if (!next_record(lines, tok)) ctx.fail_at_line(lines.line_number(), "missing OFF counts");
    first = 0;
  }
  const std::uint64_t counts_line = lines.line_number();
  std::uint64_t nv = 0, nf = 0;
  if (tok.size() < first + 2 || !parse_uint64(tok[first], nv) ||
      !parse_uint64(tok[first + 1], nf)) {
    ctx.fail_at_line(counts_line, "bad OFF counts line (expected: vertices faces edges)");
  }
  // A vertex line takes at least 6 bytes ("0 0 0\n"), a face line at least 2: refuse counts the
  // file cannot hold before reserving anything.
  const std::uint64_t left = ctx.data.size() - lines.position();
  if (nv > left / 6 || nf > left / 2 || 6 * nv + 2 * nf > left + 1) {
    ctx.fail_at_line(counts_line, "unexpected end of file: the header declares " +
                                      std::to_string(nv) + " vertices and " + std::to_string(nf) +
                                      " faces, more than the remaining " + std::to_string(left) +
                                      " bytes can hold");
  }
  FileLocation counts_where;
  counts_where.line = counts_line;
  ctx.check_face_budget(nf, counts_where);
  if (nv > std::uint64_t(std::numeric_limits<int>::max()))
    ctx.fail_at_line(counts_line, "too many vertices");

  return {nv, nf};
}

void read_off_vertices(const ReadContext& ctx, LineReader& lines, std::uint64_t nv,
                       MeshBuilder& out) {
  std::vector<std::string_view> tok;
  out.xyz.reserve(3 * nv);
  for (std::uint64_t i = 0; i < nv; ++i) {
    if (!next_record(lines, tok)) {
      ctx.fail_at_line(lines.line_number(), "unexpected end of file: " + std::to_string(i) +
                                                " of " + std::to_string(nv) + " vertices read");
    }
    const std::uint64_t ln = lines.line_number();
    if (tok.size() < 3) ctx.fail_at_line(ln, "vertex needs 3 coordinates");
    double xyz[3];
    for (int k = 0; k < 3; ++k) {
      if (!parse_double(tok[std::size_t(k)], xyz[k])) {
        ctx.fail_at_line(ln, "bad vertex coordinate " + quoted(tok[std::size_t(k)]));
      }
      if (!std::isfinite(xyz[k])) ctx.fail_at_line(ln, "NaN or infinite vertex coordinate");
    }
    out.add_vertex(xyz[0], xyz[1], xyz[2]);
  }

}

// Faces of any size, fanned into triangles; faces of fewer than three corners are skipped.
void read_off_faces(const ReadContext& ctx, LineReader& lines, std::uint64_t nv, std::uint64_t nf,
                    MeshBuilder& out) {
  std::vector<std::string_view> tok;
  out.tri.reserve(nf);
  std::vector<int> corners;
  std::uint64_t triangles = 0, short_faces = 0;
  for (std::uint64_t f = 0; f < nf; ++f) {
    if (!next_record(lines, tok)) {
      ctx.fail_at_line(lines.line_number(), "unexpected end of file: " + std::to_string(f) +
                                                " of " + std::to_string(nf) + " faces read");
    }
    const std::uint64_t ln = lines.line_number();
    std::uint64_t n = 0;
    if (!parse_uint64(tok[0], n)) ctx.fail_at_line(ln, "bad face size " + quoted(tok[0]));
    if (tok.size() - 1 < n) {
      ctx.fail_at_line(ln, "face has " + std::to_string(tok.size() - 1) + " indices, expected " +
                               std::to_string(n));
    }
    corners.clear();
    for (std::size_t k = 1; k <= n; ++k) {
      std::int64_t v = 0;
      if (!parse_int64(tok[k], v)) ctx.fail_at_line(ln, "bad face index " + quoted(tok[k]));
      if (v < 0 || std::uint64_t(v) >= nv) {
        ctx.fail_at_line(ln, "face index " + std::to_string(v) + " out of range (the file has " +
                                 std::to_string(nv) + " vertices)");
      }
      corners.push_back(static_cast<int>(v));
    }
    if (n < 3) {
      ++short_faces;
      continue;
    }
    triangles += n - 2;
    FileLocation where;
    where.line = ln;
    ctx.check_face_budget(triangles, where);
    add_fan(corners.data(), corners.size(), out);
    ++out.polygons;
  }
  if (short_faces > 0) {
    ctx.warn(std::to_string(short_faces) + " faces with fewer than 3 corners skipped");
  }
}

}  // namespace

void read_off(const ReadContext& ctx, MeshBuilder& out) {
  LineReader lines(ctx.data);
  const OffCounts counts = read_off_header(ctx, lines);
  read_off_vertices(ctx, lines, counts.vertices, out);
  read_off_faces(ctx, lines, counts.vertices, counts.faces, out);
}

std::string off_contents(const TriMesh& mesh) {
  std::string out = "OFF\n# written by WireSculpt\n";
  out += std::to_string(mesh.V.rows()) + " " + std::to_string(mesh.F.rows()) + " 0\n";
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (k > 0) out += ' ';
      append_number(out, mesh.V(i, k));
    }
    out += '\n';
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    out += "3";
    for (int k = 0; k < 3; ++k) out += ' ' + std::to_string(mesh.F(f, k));
    out += '\n';
  }
  return out;
}

}  // namespace ws::io_detail
