// Wavefront OBJ: read in one pass over the text, line by line, written as plain "v" and "f"
// lines. Only "v" and "f" lines matter; everything else (normals, texture coordinates, groups,
// materials) is skipped. The reader is strict where lenient readers guess: an unparsable
// coordinate, a corner index of 0 or beyond the vertices defined above it is an error with its
// line number; coordinates are parsed correctly rounded (exact round trips); polygons of any size
// are triangulated whole. (An earlier version handed the checked text to tinyobjloader for a
// second parse; it produced nothing this pass has not, and took a third of the reading time.)
#include <climits>
#include <cmath>

#include "wiresculpt/mesh/io_formats.h"

namespace ws::io_detail {

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }

// Splits at spaces and tabs only, the separators tinyobjloader knows.
void split_obj(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    tokens.push_back(line.substr(start, i - start));
  }
}

// The keyword of an OBJ line the way tinyobjloader sees it: leading blanks skipped, then the
// keyword must be followed by a blank.
bool has_keyword(std::string_view line, char keyword) {
  std::size_t i = 0;
  while (i < line.size() && is_blank(line[i])) ++i;
  return i + 1 < line.size() && line[i] == keyword && is_blank(line[i + 1]);
}

// One part of a face corner ("7" of "7/2/5"); zero and values beyond int are refused the way
// tinyobjloader would misread them.
bool parse_obj_index(std::string_view part, std::int64_t& out) {
  return parse_int64(part, out) && out != 0 && out >= -std::int64_t(INT_MAX) &&
         out <= std::int64_t(INT_MAX);
}

struct ObjScan {
  std::uint64_t vertices = 0;
  std::vector<double> xyz;                   // 3 per 'v' line
  std::vector<std::uint32_t> polygon_sizes;  // of the faces with at least 3 corners, in order
  std::vector<int> corners;                  // their vertices, 0-based, polygon after polygon
  std::uint64_t triangles = 0;
  std::uint64_t short_faces = 0;  // faces with fewer than 3 corners (tinyobjloader drops them)
};

ObjScan scan_obj(const ReadContext& ctx) {
  if (const std::size_t bad = find_binary_byte(ctx.data); bad != std::string_view::npos) {
    ctx.fail_at_byte(bad, "content does not look like OBJ text (binary data)");
  }
  ObjScan scan;
  std::uint64_t face_lines = 0;
  LineReader lines(ctx.data);
  std::string_view line;
  std::vector<std::string_view> tokens;
  while (lines.next(line)) {
    const std::uint64_t ln = lines.line_number();
    if (has_keyword(line, 'v')) {
      split_obj(line, tokens);
      if (tokens.size() < 4) ctx.fail_at_line(ln, "vertex needs 3 coordinates");
      for (int k = 1; k <= 3; ++k) {
        double& value = scan.xyz.emplace_back();
        if (!parse_double(tokens[std::size_t(k)], value)) {
          ctx.fail_at_line(ln, "bad vertex coordinate " + quoted(tokens[std::size_t(k)]));
        }
        if (!std::isfinite(value)) ctx.fail_at_line(ln, "NaN or infinite vertex coordinate");
      }
      ++scan.vertices;
      if (scan.vertices > std::uint64_t(INT_MAX)) ctx.fail_at_line(ln, "too many vertices");
    } else if (has_keyword(line, 'f')) {
      ++face_lines;
      split_obj(line, tokens);
      const std::size_t corners = tokens.size() - 1;
      for (std::size_t c = 1; c < tokens.size(); ++c) {
        const std::string_view tok = tokens[c];
        // "v", "v/t", "v//n" or "v/t/n": tinyobjloader needs every part present except an empty
        // texture part before a normal part.
        std::string_view parts[3];
        std::size_t num_parts = 0;
        std::size_t start = 0;
        for (;;) {
          const std::size_t slash = tok.find('/', start);
          if (num_parts == 3) ctx.fail_at_line(ln, "bad face corner " + quoted(tok));
          parts[num_parts++] =
              tok.substr(start, slash == std::string_view::npos ? tok.npos : slash - start);
          if (slash == std::string_view::npos) break;
          start = slash + 1;
        }
        std::int64_t index = 0;
        std::int64_t other = 0;
        const bool good = parse_obj_index(parts[0], index) &&
                          (num_parts < 2 || (num_parts == 3 && parts[1].empty()) ||
                           parse_obj_index(parts[1], other)) &&
                          (num_parts < 3 || parse_obj_index(parts[2], other));
        if (!good) ctx.fail_at_line(ln, "bad face corner " + quoted(tok));
        // Faces may only name vertices defined above them (tinyobjloader resolves indices as
        // it goes, and the OBJ specification numbers vertices as they appear).
        const std::uint64_t magnitude = index < 0 ? std::uint64_t(-index) : std::uint64_t(index);
        if (magnitude > scan.vertices) {
          ctx.fail_at_line(ln, "face index " + std::to_string(index) + " out of range (only " +
                                   std::to_string(scan.vertices) + " vertices before this line)");
        }
        // 1-based, or negative: counted back from the last vertex defined so far.
        scan.corners.push_back(static_cast<int>(index > 0 ? index - 1
                                                          : std::int64_t(scan.vertices) + index));
      }
      if (corners < 3) {
        scan.corners.resize(scan.corners.size() - corners);
        ++scan.short_faces;
        continue;
      }
      scan.polygon_sizes.push_back(static_cast<std::uint32_t>(corners));
      scan.triangles += corners - 2;
      FileLocation where;
      where.line = ln;
      ctx.check_face_budget(scan.triangles, where);
    }
  }
  if (scan.vertices == 0 && face_lines == 0) {
    ctx.fail("content does not look like OBJ (no 'v' or 'f' lines)");
  }
  if (scan.polygon_sizes.empty()) ctx.fail("no faces");
  return scan;
}

}  // namespace

void read_obj(const ReadContext& ctx, MeshBuilder& out) {
  ObjScan scan = scan_obj(ctx);
  if (scan.short_faces > 0) {
    ctx.warn(std::to_string(scan.short_faces) + " faces with fewer than 3 corners skipped");
  }

  out.xyz = std::move(scan.xyz);
  out.tri.reserve(scan.triangles);
  out.polygons = scan.polygon_sizes.size();
  std::size_t next = 0;
  for (const std::uint32_t n : scan.polygon_sizes) {
    add_fan(scan.corners.data() + next, n, out);
    next += n;
  }
}

std::string obj_contents(const TriMesh& mesh) {
  std::string out = "# written by WireSculpt\n";
  out.reserve(out.size() + std::size_t(mesh.V.rows()) * 60 + std::size_t(mesh.F.rows()) * 30);
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
    out += "v";
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_number(out, mesh.V(i, k));
    }
    out += '\n';
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    out += "f";
    for (int k = 0; k < 3; ++k) out += ' ' + std::to_string(mesh.F(f, k) + 1);
    out += '\n';
  }
  return out;
}

}  // namespace ws::io_detail
