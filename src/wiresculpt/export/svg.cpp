#include "wiresculpt/export/svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>

namespace ws {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string points_attr(const std::vector<Vec2>& pts) {
  std::string s;
  s.reserve(pts.size() * 14);
  for (const Vec2& p : pts) {
    if (!s.empty()) s += ' ';
    s += num(p.x());
    s += ',';
    s += num(p.y());
  }
  return s;
}

// Douglas-Peucker on an open polyline, keeping both ends.
void simplify_open(const std::vector<Vec2>& in, std::size_t a, std::size_t b, double tol,
                   std::vector<char>& keep) {
  if (b <= a + 1) return;
  const Vec2 d = in[b] - in[a];
  const double len = d.norm();
  double worst = -1.0;
  std::size_t at = a;
  for (std::size_t i = a + 1; i < b; ++i) {
    const Vec2 r = in[i] - in[a];
    const double dist = len > 0.0 ? std::abs(d.x() * r.y() - d.y() * r.x()) / len : r.norm();
    if (dist > worst) {
      worst = dist;
      at = i;
    }
  }
  if (worst > tol) {
    keep[at] = 1;
    simplify_open(in, a, at, tol, keep);
    simplify_open(in, at, b, tol, keep);
  }
}

Polygon2 simplify_closed(const Polygon2& loop, double tol) {
  if (loop.size() < 8) return loop;
  // Split at the point farthest from the first, simplify both halves.
  std::size_t far = 0;
  double best = -1.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const double d = (loop[i] - loop[0]).squaredNorm();
    if (d > best) {
      best = d;
      far = i;
    }
  }
  std::vector<Vec2> ring(loop);
  ring.push_back(loop[0]);
  std::vector<char> keep(ring.size(), 0);
  keep[0] = keep[far] = keep.back() = 1;
  simplify_open(ring, 0, far, tol, keep);
  simplify_open(ring, far, ring.size() - 1, tol, keep);
  Polygon2 out;
  for (std::size_t i = 0; i + 1 < ring.size(); ++i)
    if (keep[i]) out.push_back(ring[i]);
  return out;
}

// The projected mesh on a grid of square cells: `raster` cells along the longer side of its
// projection, plus one empty cell of padding on every side.
struct ProjectedGrid {
  std::vector<Vec2> q;  // projected vertices, in grid units
  Vec2 origin = Vec2::Zero();
  double cell = 1.0;
  int w = 0, h = 0;

  ProjectedGrid(const TriMesh& mesh, const std::function<Vec2(const Vec3&)>& project, int raster)
      : q(mesh.num_vertices()) {
    Vec2 lo = Vec2::Constant(INFINITY), hi = Vec2::Constant(-INFINITY);
    for (int i = 0; i < mesh.num_vertices(); ++i) {
      q[i] = project(mesh.vertex(i));
      lo = lo.cwiseMin(q[i]);
      hi = hi.cwiseMax(q[i]);
    }
    const Vec2 ext = (hi - lo).cwiseMax(Vec2::Constant(1e-12));
    cell = std::max(ext.x(), ext.y()) / raster;
    w = static_cast<int>(std::ceil(ext.x() / cell)) + 3;
    h = static_cast<int>(std::ceil(ext.y() / cell)) + 3;
    origin = lo - Vec2(cell, cell);
    for (Vec2& p : q) p = (p - origin) / cell;
  }

  Vec2 to_grid(const Vec2& p) const { return (p - origin) / cell; }

  // Calls fn(i, j, b) for every cell whose centre lies in face f, with b the centre's barycentric
  // coordinates; returns false when the face covers no cell centre (or is degenerate).
  template <class Fn>
  bool for_cells_in_face(const TriMesh& mesh, int f, Fn&& fn) const {
    const Vec2 p[3] = {q[mesh.F(f, 0)], q[mesh.F(f, 1)], q[mesh.F(f, 2)]};
    const double area =
        (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
    if (std::abs(area) < 1e-14) return false;
    const int i0 =
        std::max(0, static_cast<int>(std::floor(std::min({p[0].x(), p[1].x(), p[2].x()}))));
    const int i1 =
        std::min(w - 1, static_cast<int>(std::ceil(std::max({p[0].x(), p[1].x(), p[2].x()}))));
    const int j0 =
        std::max(0, static_cast<int>(std::floor(std::min({p[0].y(), p[1].y(), p[2].y()}))));
    const int j1 =
        std::min(h - 1, static_cast<int>(std::ceil(std::max({p[0].y(), p[1].y(), p[2].y()}))));
    bool any = false;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const Vec2 c(i + 0.5, j + 0.5);
        Vec3 b;
        for (int k = 0; k < 3; ++k) {
          const Vec2 a = p[(k + 1) % 3], e = p[(k + 2) % 3];
          b[k] = ((e - a).x() * (c - a).y() - (e - a).y() * (c - a).x()) / area;
        }
        if (b.minCoeff() < 0.0) continue;
        any = true;
        fn(i, j, b);
      }
    return any;
  }
};

}  // namespace

std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

SvgDocument::SvgDocument(double width, double height, std::string background)
    : width_(width), height_(height), background_(std::move(background)) {
  size_attrs_ = "width=\"" + num(width) + "\" height=\"" + num(height) + "\"";
}

void SvgDocument::set_physical_size_mm(double width_mm, double height_mm) {
  size_attrs_ = "width=\"" + num(width_mm) + "mm\" height=\"" + num(height_mm) + "mm\"";
}

void SvgDocument::polyline(const std::vector<Vec2>& points, const std::string& stroke, double width,
                           bool closed, double opacity) {
  if (points.size() < 2) return;
  body_ += closed ? "<polygon" : "<polyline";
  body_ += " fill=\"none\" stroke=\"" + stroke + "\" stroke-width=\"" + num(width) +
           "\" stroke-linejoin=\"round\" stroke-linecap=\"round\"";
  if (opacity < 1.0) body_ += " stroke-opacity=\"" + num(opacity) + "\"";
  body_ += " points=\"" + points_attr(points) + "\"/>\n";
}

void SvgDocument::polygons(const std::vector<Polygon2>& polys, const std::string& fill,
                           const std::string& stroke, double stroke_width) {
  std::string d;
  for (const Polygon2& p : polys) {
    if (p.size() < 3) continue;
    d += 'M';
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (i) d += 'L';
      d += num(p[i].x()) + ',' + num(p[i].y());
    }
    d += 'Z';
  }
  if (d.empty()) return;
  body_ += "<path fill=\"" + fill + "\" fill-rule=\"evenodd\" stroke=\"" + stroke +
           "\" stroke-width=\"" + num(stroke_width) + "\" d=\"" + d + "\"/>\n";
}

void SvgDocument::circle(const Vec2& c, double r, const std::string& fill,
                         const std::string& stroke, double stroke_width) {
  body_ += "<circle cx=\"" + num(c.x()) + "\" cy=\"" + num(c.y()) + "\" r=\"" + num(r) +
           "\" fill=\"" + fill + "\" stroke=\"" + stroke + "\" stroke-width=\"" +
           num(stroke_width) + "\"/>\n";
}

void SvgDocument::line(const Vec2& a, const Vec2& b, const std::string& stroke, double width) {
  body_ += "<line x1=\"" + num(a.x()) + "\" y1=\"" + num(a.y()) + "\" x2=\"" + num(b.x()) +
           "\" y2=\"" + num(b.y()) + "\" stroke=\"" + stroke + "\" stroke-width=\"" + num(width) +
           "\" stroke-linecap=\"round\"/>\n";
}

void SvgDocument::text(const Vec2& at, const std::string& s, double size, const std::string& fill,
                       const std::string& anchor) {
  body_ += "<text x=\"" + num(at.x()) + "\" y=\"" + num(at.y()) + "\" font-size=\"" + num(size) +
           "\" font-family=\"sans-serif\" fill=\"" + fill + "\" text-anchor=\"" + anchor + "\">" +
           xml_escape(s) + "</text>\n";
}

void SvgDocument::raw(const std::string& markup) { body_ += markup; }

std::string SvgDocument::str() const {
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" " + size_attrs_ +
         " viewBox=\"0 0 " + num(width_) + " " + num(height_) + "\">\n";
  if (background_ != "none")
    out += "<rect width=\"100%\" height=\"100%\" fill=\"" + background_ + "\"/>\n";
  out += body_;
  out += "</svg>\n";
  return out;
}

Fit2::Fit2(const Vec2& lo, const Vec2& hi, double w, double h, double margin)
    : min(lo), max(hi), height(h) {
  const Vec2 ext = (hi - lo).cwiseMax(Vec2::Constant(1e-12));
  scale = std::min((w - 2 * margin) / ext.x(), (h - 2 * margin) / ext.y());
  offset = Vec2(0.5 * (w - scale * ext.x()), 0.5 * (h - scale * ext.y()));
}

Vec2 Fit2::operator()(const Vec2& p) const {
  return Vec2(offset.x() + scale * (p.x() - min.x()),
              height - offset.y() - scale * (p.y() - min.y()));
}

std::vector<Polygon2> silhouette_outline(const TriMesh& mesh,
                                         const std::function<Vec2(const Vec3&)>& project,
                                         int raster) {
  std::vector<Polygon2> loops;
  if (mesh.num_faces() == 0 || raster < 4) return loops;
  const ProjectedGrid grid(mesh, project, raster);
  const int w = grid.w, h = grid.h;
  const Vec2 origin = grid.origin;
  const double cell = grid.cell;
  std::vector<char> filled(static_cast<std::size_t>(w) * h, 0);
  auto at = [&](int i, int j) -> char& { return filled[static_cast<std::size_t>(j) * w + i]; };
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const bool any =
        grid.for_cells_in_face(mesh, f, [&](int i, int j, const Vec3&) { at(i, j) = 1; });
    // Triangles smaller than a cell still mark the cell they fall in.
    if (!any) {
      const Vec2 c = (grid.q[mesh.F(f, 0)] + grid.q[mesh.F(f, 1)] + grid.q[mesh.F(f, 2)]) / 3.0;
      at(std::clamp(static_cast<int>(c.x()), 0, w - 1),
         std::clamp(static_cast<int>(c.y()), 0, h - 1)) = 1;
    }
  }

  // Directed boundary edges between filled and empty cells, filled on the left (y up).
  using Key = std::int64_t;
  auto key = [&](int x, int y) -> Key { return static_cast<Key>(y) * (w + 1) + x; };
  std::unordered_multimap<Key, std::pair<int, int>> out_edges;  // start -> end lattice point
  auto empty = [&](int i, int j) { return i < 0 || j < 0 || i >= w || j >= h || !at(i, j); };
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      if (!at(i, j)) continue;
      if (empty(i, j - 1)) out_edges.emplace(key(i, j), std::pair{i + 1, j});
      if (empty(i + 1, j)) out_edges.emplace(key(i + 1, j), std::pair{i + 1, j + 1});
      if (empty(i, j + 1)) out_edges.emplace(key(i + 1, j + 1), std::pair{i, j + 1});
      if (empty(i - 1, j)) out_edges.emplace(key(i, j + 1), std::pair{i, j});
    }

  // Chain into loops, in a deterministic order (by lattice position).
  std::vector<std::pair<Key, std::pair<int, int>>> starts(out_edges.begin(), out_edges.end());
  std::sort(starts.begin(), starts.end());
  for (const auto& [k0, e0] : starts) {
    auto range = out_edges.equal_range(k0);
    auto it =
        std::find_if(range.first, range.second, [&](const auto& kv) { return kv.second == e0; });
    if (it == range.second) continue;  // already used
    std::vector<Vec2> corners;
    const int sx = static_cast<int>(k0 % (w + 1)), sy = static_cast<int>(k0 / (w + 1));
    corners.emplace_back(sx, sy);
    std::pair<int, int> cur = it->second;
    out_edges.erase(it);
    while (!(cur.first == sx && cur.second == sy)) {
      corners.emplace_back(cur.first, cur.second);
      auto r = out_edges.equal_range(key(cur.first, cur.second));
      if (r.first == r.second) break;  // cannot happen on a valid boundary
      const std::pair<int, int> next = r.first->second;
      out_edges.erase(r.first);
      cur = next;
    }
    if (corners.size() < 4) continue;
    // Edge midpoints cut the staircase corners; then simplify to half a cell.
    Polygon2 loop;
    loop.reserve(corners.size());
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const Vec2 m = 0.5 * (corners[i] + corners[(i + 1) % corners.size()]);
      loop.push_back(origin + cell * m);
    }
    loops.push_back(simplify_closed(loop, 0.5 * cell));
  }
  return loops;
}

DepthImage::DepthImage(const TriMesh& mesh, const std::function<Vec2(const Vec3&)>& project,
                       const std::function<double(const Vec3&)>& depth, int raster)
    : project_(project), depth_(depth) {
  if (mesh.num_faces() == 0) return;
  const ProjectedGrid grid(mesh, project, raster);
  origin_ = grid.origin;
  cell_ = grid.cell;
  w_ = grid.w;
  h_ = grid.h;
  std::vector<double> d(mesh.num_vertices());
  for (int i = 0; i < mesh.num_vertices(); ++i) d[i] = depth(mesh.vertex(i));
  z_.assign(static_cast<std::size_t>(w_) * h_, std::numeric_limits<float>::infinity());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const double z[3] = {d[mesh.F(f, 0)], d[mesh.F(f, 1)], d[mesh.F(f, 2)]};
    grid.for_cells_in_face(mesh, f, [&](int i, int j, const Vec3& b) {
      float& cell = z_[static_cast<std::size_t>(j) * w_ + i];
      cell = std::min(cell, static_cast<float>(b[0] * z[0] + b[1] * z[1] + b[2] * z[2]));
    });
  }
}

bool DepthImage::visible(const Vec3& p, double tolerance) const {
  if (z_.empty()) return true;
  const Vec2 g = (project_(p) - origin_) / cell_;
  const int ci = static_cast<int>(std::floor(g.x())), cj = static_cast<int>(std::floor(g.y()));
  const double dp = depth_(p);
  // Visible when p is in front of (or on) the surface seen in any of the 3x3 cells around it:
  // at grazing angles, along the silhouette, the depth changes by more than the tolerance from
  // one cell to the next, and the cell's own centre may sample a nearer part.
  bool any_cell = false;
  for (int j = cj - 1; j <= cj + 1; ++j)
    for (int i = ci - 1; i <= ci + 1; ++i) {
      if (i < 0 || j < 0 || i >= w_ || j >= h_) continue;
      const float z = z_[static_cast<std::size_t>(j) * w_ + i];
      if (!std::isfinite(z)) continue;
      any_cell = true;
      if (dp <= static_cast<double>(z) + tolerance) return true;
    }
  return !any_cell;
}

}  // namespace ws
