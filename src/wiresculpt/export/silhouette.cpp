// The silhouette outline and the depth image of svg.h: the mesh's projection rasterised on a
// grid of square cells.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "wiresculpt/export/svg.h"

namespace ws {
namespace {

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

// The cells the projected mesh covers (row by row, w x h).
std::vector<char> covered_cells(const TriMesh& mesh, const ProjectedGrid& grid) {
  const int w = grid.w, h = grid.h;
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
  return filled;
}

using LatticeKey = std::int64_t;
using BoundaryEdges = std::unordered_multimap<LatticeKey, std::pair<int, int>>;

// Directed boundary edges between covered and empty cells, covered on the left (y up), keyed by
// their start lattice point (y * (w + 1) + x) and giving their end point.
BoundaryEdges boundary_edges(const std::vector<char>& filled, int w, int h) {
  auto key = [&](int x, int y) -> LatticeKey { return static_cast<LatticeKey>(y) * (w + 1) + x; };
  auto full = [&](int i, int j) { return filled[static_cast<std::size_t>(j) * w + i] != 0; };
  auto empty = [&](int i, int j) { return i < 0 || j < 0 || i >= w || j >= h || !full(i, j); };
  BoundaryEdges out_edges;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      if (!full(i, j)) continue;
      if (empty(i, j - 1)) out_edges.emplace(key(i, j), std::pair{i + 1, j});
      if (empty(i + 1, j)) out_edges.emplace(key(i + 1, j), std::pair{i + 1, j + 1});
      if (empty(i, j + 1)) out_edges.emplace(key(i + 1, j + 1), std::pair{i, j + 1});
      if (empty(i - 1, j)) out_edges.emplace(key(i, j + 1), std::pair{i, j});
    }
  return out_edges;
}

// Chains the boundary edges into closed loops of lattice corners, in a deterministic order (by
// lattice position); each edge is used once.
std::vector<std::vector<Vec2>> chain_loops(BoundaryEdges out_edges, int w) {
  auto key = [&](int x, int y) -> LatticeKey { return static_cast<LatticeKey>(y) * (w + 1) + x; };
  std::vector<std::pair<LatticeKey, std::pair<int, int>>> starts(out_edges.begin(),
                                                                 out_edges.end());
  std::sort(starts.begin(), starts.end());
  std::vector<std::vector<Vec2>> loops;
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
    loops.push_back(std::move(corners));
  }
  return loops;
}

}  // namespace

std::vector<Polygon2> silhouette_outline(const TriMesh& mesh,
                                         const std::function<Vec2(const Vec3&)>& project,
                                         int raster) {
  std::vector<Polygon2> loops;
  if (mesh.num_faces() == 0 || raster < 4) return loops;
  const ProjectedGrid grid(mesh, project, raster);
  const std::vector<char> filled = covered_cells(mesh, grid);
  for (const std::vector<Vec2>& corners :
       chain_loops(boundary_edges(filled, grid.w, grid.h), grid.w)) {
    if (corners.size() < 4) continue;
    // Edge midpoints cut the staircase corners; then simplify to half a cell.
    Polygon2 loop;
    loop.reserve(corners.size());
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const Vec2 m = 0.5 * (corners[i] + corners[(i + 1) % corners.size()]);
      loop.push_back(grid.origin + grid.cell * m);
    }
    loops.push_back(simplify_closed(loop, 0.5 * grid.cell));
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
