// The tests' shapes, in one place. The library's procedural shapes (mesh/shapes.h: icosphere,
// disk, tube, torus) are used as they are; here are make_mesh for hand-made meshes and the shapes
// with known geometry that only the tests need. The models (the shared meshes, the bundled Spot)
// are found through support/models.h.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <vector>

#include "wiresculpt/mesh/shapes.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws::test {

// A mesh from a vertex list and a face list (three vertex indices per face).
inline TriMesh make_mesh(const std::vector<Vec3>& v, const std::vector<std::array<int, 3>>& f) {
  TriMesh m;
  m.V.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i)
    m.V.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i)
    m.F.row(static_cast<Eigen::Index>(i)) << f[i][0], f[i][1], f[i][2];
  return m;
}

// Octahedron subdivided `levels` times, vertices projected on the sphere of radius r: a sphere
// tessellated differently from shapes::icosphere (vertices of valence 4 and 6).
inline TriMesh octa_sphere(int levels, double r = 1.0) {
  std::vector<Vec3> v{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<std::array<int, 3>> f{{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                    {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((0.5 * (v[a] + v[b])).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& t : f) {
      const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      g.push_back({t[0], ab, ca});
      g.push_back({ab, t[1], bc});
      g.push_back({ca, bc, t[2]});
      g.push_back({ab, bc, ca});
    }
    f.swap(g);
  }
  for (auto& p : v) p *= r;
  return make_mesh(v, f);
}

// Upper unit hemisphere (z >= 0) as a latitude-longitude grid: a pole and `rings` rings of
// `segments` vertices; the last ring is the boundary circle in the plane z = 0.
inline TriMesh hemisphere(int rings, int segments) {
  std::vector<Vec3> v{{0, 0, 1}};
  std::vector<std::array<int, 3>> f;
  for (int i = 1; i <= rings; ++i) {
    const double theta = 0.5 * std::numbers::pi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / segments;
      v.emplace_back(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                     i == rings ? 0.0 : std::cos(theta));
    }
  }
  auto id = [&](int ring, int j) { return 1 + (ring - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) f.push_back({0, id(1, j), id(1, j + 1)});
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return make_mesh(v, f);
}

// Grid on a (u, v) parameter rectangle, periodic in u (n_u columns) and optionally in v.
// pos(i, j) gives vertex positions; faces are wound so that du x dv is the outward normal. The
// diagonals of the quads alternate, so the triangulation has no preferred direction (the
// library's tube and torus cut every quad the same way); the curvature tests need that.
template <class Pos>
TriMesh alternating_grid(int n_u, int n_v, bool periodic_v, Pos&& pos) {
  std::vector<Vec3> V;
  std::vector<std::array<int, 3>> F;
  const int rows = periodic_v ? n_v : n_v + 1;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < n_u; ++i) V.push_back(pos(i, j));
  auto id = [&](int i, int j) { return (j % rows) * n_u + (i % n_u); };
  for (int j = 0; j < n_v; ++j) {
    for (int i = 0; i < n_u; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2 == 0) {
        F.push_back({a, b, c});
        F.push_back({a, c, d});
      } else {
        F.push_back({a, b, d});
        F.push_back({b, c, d});
      }
    }
  }
  return make_mesh(V, F);
}

// Open cylinder of radius r along z from -length/2 to length/2: `segments` around, `rings`
// rows of quads along, alternating diagonals. Outward normals.
inline TriMesh alternating_cylinder(int segments, int rings, double r, double length) {
  return alternating_grid(segments, rings, false, [&](int i, int j) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    return Vec3(r * std::cos(a), r * std::sin(a), -0.5 * length + length * j / rings);
  });
}

// Torus about z: centre-line radius R, tube radius r, alternating diagonals. theta (the tube
// angle, n_minor steps) is 0 on the outer equator. Outward normals.
inline TriMesh alternating_torus(int n_major, int n_minor, double R, double r) {
  // u = the angle about z, v = the tube angle: d/du x d/dv points outward.
  return alternating_grid(n_major, n_minor, true, [&](int i, int j) {
    const double ph = 2.0 * std::numbers::pi * i / n_major;
    const double th = 2.0 * std::numbers::pi * j / n_minor;
    return Vec3((R + r * std::cos(th)) * std::cos(ph), (R + r * std::cos(th)) * std::sin(ph),
                r * std::sin(th));
  });
}

// Ellipsoid with semi-axes (a, b, c): a scaled icosphere (strictly convex).
inline TriMesh ellipsoid(int subdivisions, double a, double b, double c) {
  TriMesh m = shapes::icosphere(subdivisions, 1.0);
  for (int i = 0; i < m.num_vertices(); ++i)
    m.V.row(i) = m.V.row(i).cwiseProduct(Eigen::RowVector3d(a, b, c));
  return m;
}

// Box [-h, h]^3 with its edges and corners rounded to radius rho (the Minkowski sum of a box of
// half size h - rho and a ball of radius rho), n x n quads per face before rounding. Points of a
// cube grid are mapped to p = core + rho * (q - core) / |q - core|, core = clamp(q, -(h - rho),
// h - rho), so flat parts stay flat and each edge becomes a quarter cylinder of radius rho.
inline TriMesh rounded_box(int n, double h, double rho) {
  std::vector<Vec3> V;
  std::vector<std::array<int, 3>> F;
  std::map<std::array<long, 3>, int> index;
  auto vid = [&](const Vec3& q) {
    const std::array<long, 3> key = {std::lround(q.x() * 1e6), std::lround(q.y() * 1e6),
                                     std::lround(q.z() * 1e6)};
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    const double a = h - rho;
    const Vec3 core = q.cwiseMax(Vec3::Constant(-a)).cwiseMin(Vec3::Constant(a));
    V.push_back(core + rho * (q - core).normalized());
    return index[key] = static_cast<int>(V.size()) - 1;
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = -1; side <= 1; side += 2) {
      const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
      auto q = [&](int i, int j) {
        Vec3 p;
        p[axis] = side * h;
        p[ua] = -h + 2.0 * h * i / n;
        p[va] = -h + 2.0 * h * j / n;
        return p;
      };
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          const int a = vid(q(i, j)), b = vid(q(i + 1, j)), c = vid(q(i + 1, j + 1)),
                    d = vid(q(i, j + 1));
          // ua x va = +axis: counter-clockwise seen from outside on the + side.
          if (side > 0) {
            F.push_back({a, b, c});
            F.push_back({a, c, d});
          } else {
            F.push_back({a, c, b});
            F.push_back({a, d, c});
          }
        }
      }
    }
  }
  return make_mesh(V, F);
}

// A mesh being edited face by face (needle_mesh, flipped_mesh): vertex and face lists and the
// face on each directed edge.
struct EditableMesh {
  std::vector<Vec3> V;
  std::vector<std::array<int, 3>> F;
  std::map<std::pair<int, int>, int> face_of;  // directed edge -> face
  explicit EditableMesh(const TriMesh& base) {
    for (int i = 0; i < base.num_vertices(); ++i) V.push_back(base.vertex(i));
    for (int f = 0; f < base.num_faces(); ++f)
      F.push_back({base.F(f, 0), base.F(f, 1), base.F(f, 2)});
    for (int f = 0; f < static_cast<int>(F.size()); ++f) attach(f);
  }
  void attach(int f) {
    for (int k = 0; k < 3; ++k) face_of[{F[f][k], F[f][(k + 1) % 3]}] = f;
  }
  // The corner of the face across edge a->b that is neither a nor b, and that face; -1 when a->b
  // has no face on its other side.
  std::pair<int, int> across(int a, int b) const {
    const auto it = face_of.find({b, a});
    if (it == face_of.end()) return {-1, -1};
    for (int j = 0; j < 3; ++j)
      if (F[it->second][j] != a && F[it->second][j] != b) return {it->second, F[it->second][j]};
    return {-1, -1};
  }
};

// A mesh full of needles and slivers on the same surface as `base` (a closed, consistently
// oriented mesh): `splits` times, a random face's random edge is split at a random point of it
// (uniform in [t_min, 1 - t_min] along the edge) and both faces on the edge are cut from the new
// vertex to their opposite corners. New vertices lie on the old edges, so the surface (and its
// exact geodesics) is the polyhedron `base`, tessellated with triangles that get thinner each
// time a neighbourhood is split again. Deterministic for a given seed.
inline TriMesh needle_mesh(const TriMesh& base, int splits, unsigned seed = 1,
                           double t_min = 0.15) {
  EditableMesh e(base);
  auto& V = e.V;
  auto& F = e.F;
  std::mt19937 rng(seed);
  for (int s = 0; s < splits; ++s) {
    const int f = static_cast<int>(rng() % F.size()), k = static_cast<int>(rng() % 3);
    const double t = t_min + (1.0 - 2.0 * t_min) * static_cast<double>(rng() % 1000) / 999.0;
    const int a = F[f][k], b = F[f][(k + 1) % 3], c = F[f][(k + 2) % 3];
    const auto [g, d] = e.across(a, b);
    if (g < 0) continue;
    const int m = static_cast<int>(V.size());
    V.push_back((1.0 - t) * V[a] + t * V[b]);
    e.face_of.erase({a, b});
    e.face_of.erase({b, a});
    F[f] = {a, m, c};
    F.push_back({m, b, c});
    F[g] = {b, m, d};
    F.push_back({m, a, d});
    e.attach(f);
    e.attach(g);
    e.attach(static_cast<int>(F.size()) - 2);
    e.attach(static_cast<int>(F.size()) - 1);
  }
  return make_mesh(V, F);
}

// The same vertices as `base` (closed, consistently oriented), with `flips` random edges
// flipped in space: each time a random face's random edge a-b (faces a b c and b a d) is replaced
// by c-d, unless c-d is already an edge or either new face would turn against the old ones. The
// vertex set stays as evenly spread as the base's while the triangles become needles and caps
// (angles near 0 and near 180 degrees), the connectivity of a badly triangulated scan. The
// surface moves a little (each flip cuts across the two old faces); exact geodesics are
// measured on the result itself. Deterministic for a given seed.
inline TriMesh flipped_mesh(const TriMesh& base, int flips, unsigned seed = 1) {
  EditableMesh e(base);
  auto& V = e.V;
  auto& F = e.F;
  auto normal = [&](int a, int b, int c) { return (V[b] - V[a]).cross(V[c] - V[a]); };
  std::mt19937 rng(seed);
  for (int s = 0; s < flips; ++s) {
    const int f = static_cast<int>(rng() % F.size()), k = static_cast<int>(rng() % 3);
    const int a = F[f][k], b = F[f][(k + 1) % 3], c = F[f][(k + 2) % 3];
    const auto [g, d] = e.across(a, b);
    if (g < 0) continue;
    if (d == c || e.face_of.count({c, d}) || e.face_of.count({d, c})) continue;
    const Vec3 n0 = normal(a, b, c), n1 = normal(b, a, d);
    const Vec3 m0 = normal(c, a, d), m1 = normal(d, b, c);
    if (m0.dot(n0) <= 0 || m0.dot(n1) <= 0 || m1.dot(n0) <= 0 || m1.dot(n1) <= 0) continue;
    for (int x : {f, g})
      for (int j = 0; j < 3; ++j) e.face_of.erase({F[x][j], F[x][(j + 1) % 3]});
    F[f] = {c, a, d};
    F[g] = {d, b, c};
    e.attach(f);
    e.attach(g);
  }
  return make_mesh(V, F);
}

}  // namespace ws::test
