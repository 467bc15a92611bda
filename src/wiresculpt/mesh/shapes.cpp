#include "wiresculpt/mesh/shapes.h"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "wiresculpt/core/error.h"

namespace ws::shapes {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

TriMesh from_lists(const std::vector<Vec3>& vertices, const std::vector<Eigen::Vector3i>& faces) {
  TriMesh m;
  m.V.resize(static_cast<Eigen::Index>(vertices.size()), 3);
  for (std::size_t i = 0; i < vertices.size(); ++i) m.V.row(i) = vertices[i].transpose();
  m.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t i = 0; i < faces.size(); ++i) m.F.row(i) = faces[i].transpose();
  return m;
}

void require(bool ok, const std::string& message) {
  if (!ok) throw OptionError(message);
}

}  // namespace

TriMesh subdivide_midpoint(const TriMesh& mesh) {
  const int nv = mesh.num_vertices();
  const int nf = mesh.num_faces();
  std::vector<Vec3> vertices;
  vertices.reserve(static_cast<std::size_t>(nv) + 3 * static_cast<std::size_t>(nf) / 2 + 8);
  for (int i = 0; i < nv; ++i) vertices.push_back(mesh.vertex(i));
  // One new vertex per undirected edge, shared by the faces on both sides so the result has no
  // duplicate vertices and keeps the input's connectivity.
  std::unordered_map<std::uint64_t, int> midpoint;
  midpoint.reserve(3 * static_cast<std::size_t>(nf));
  auto mid = [&](int a, int b) {
    const std::uint64_t lo = static_cast<std::uint64_t>(std::min(a, b));
    const std::uint64_t hi = static_cast<std::uint64_t>(std::max(a, b));
    const auto [it, inserted] = midpoint.try_emplace((lo << 32) | hi, 0);
    if (inserted) {
      it->second = static_cast<int>(vertices.size());
      vertices.push_back(0.5 * (mesh.vertex(a) + mesh.vertex(b)));
    }
    return it->second;
  };
  std::vector<Eigen::Vector3i> faces;
  faces.reserve(4 * static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    const int ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    faces.emplace_back(a, ab, ca);
    faces.emplace_back(ab, b, bc);
    faces.emplace_back(ca, bc, c);
    faces.emplace_back(ab, bc, ca);
  }
  return from_lists(vertices, faces);
}

TriMesh icosphere(int subdivisions, double radius) {
  require(subdivisions >= 0 && subdivisions <= 10, "icosphere: subdivisions must be in [0, 10]");
  require(radius > 0.0 && std::isfinite(radius), "icosphere: radius must be positive");
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  const std::vector<Vec3> ico = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0},
                                 {0, -1, p}, {0, 1, p}, {0, -1, -p}, {0, 1, -p},
                                 {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  const std::vector<Eigen::Vector3i> ico_faces = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  TriMesh m = from_lists(ico, ico_faces);
  // Projecting after every step (not only at the end) keeps the triangles close to equilateral.
  m.V.rowwise().normalize();
  for (int s = 0; s < subdivisions; ++s) {
    m = subdivide_midpoint(m);
    m.V.rowwise().normalize();
  }
  m.V *= radius;
  return m;
}

TriMesh disk(int rings, double radius) {
  require(rings >= 1, "disk: rings must be at least 1");
  require(radius > 0.0 && std::isfinite(radius), "disk: radius must be positive");
  // Ring k (k = 1..rings) has 6k vertices at radius r k / rings; the centre is vertex 0. This is
  // the classic hexagonal tessellation bent onto circles: edges stay close to r / rings long.
  std::vector<Vec3> vertices = {Vec3::Zero()};
  std::vector<int> ring_start = {0};
  for (int k = 1; k <= rings; ++k) {
    ring_start.push_back(static_cast<int>(vertices.size()));
    const int n = 6 * k;
    const double rk = radius * k / rings;
    for (int j = 0; j < n; ++j) {
      const double a = kTwoPi * j / n;
      vertices.emplace_back(rk * std::cos(a), rk * std::sin(a), 0.0);
    }
  }
  std::vector<Eigen::Vector3i> faces;
  for (int j = 0; j < 6; ++j) faces.emplace_back(0, 1 + j, 1 + (j + 1) % 6);
  for (int k = 2; k <= rings; ++k) {
    // Zip the inner ring (6(k-1) vertices) to the outer one (6k) by increasing angle; every
    // triangle goes outward-then-counter-clockwise, so all normals are +z.
    const int na = 6 * (k - 1), nb = 6 * k;
    const int a0 = ring_start[k - 1], b0 = ring_start[k];
    int i = 0, j = 0;
    while (i < na || j < nb) {
      const double next_a = static_cast<double>(i + 1) / na;
      const double next_b = static_cast<double>(j + 1) / nb;
      const int ai = a0 + i % na, bj = b0 + j % nb;
      if (j < nb && (i >= na || next_b <= next_a)) {
        faces.emplace_back(ai, bj, b0 + (j + 1) % nb);
        ++j;
      } else {
        faces.emplace_back(ai, bj, a0 + (i + 1) % na);
        ++i;
      }
    }
  }
  return from_lists(vertices, faces);
}

TriMesh tube(int rings, int segments, double radius, double length) {
  require(rings >= 2, "tube: rings must be at least 2");
  require(segments >= 3, "tube: segments must be at least 3");
  require(radius > 0.0 && std::isfinite(radius), "tube: radius must be positive");
  require(length > 0.0 && std::isfinite(length), "tube: length must be positive");
  std::vector<Vec3> vertices;
  vertices.reserve(static_cast<std::size_t>(rings) * segments);
  for (int i = 0; i < rings; ++i) {
    const double z = length * i / (rings - 1);
    for (int j = 0; j < segments; ++j) {
      const double a = kTwoPi * j / segments;
      vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), z);
    }
  }
  auto id = [segments](int i, int j) { return i * segments + (j % segments); };
  std::vector<Eigen::Vector3i> faces;
  faces.reserve(2 * static_cast<std::size_t>(rings - 1) * segments);
  // (angle direction) x (+z) points outward, so these triangles face out.
  for (int i = 0; i + 1 < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      faces.emplace_back(id(i, j), id(i, j + 1), id(i + 1, j + 1));
      faces.emplace_back(id(i, j), id(i + 1, j + 1), id(i + 1, j));
    }
  }
  return from_lists(vertices, faces);
}

TriMesh torus(int n_major, int n_minor, double R, double r) {
  require(n_major >= 3 && n_minor >= 3, "torus: n_major and n_minor must be at least 3");
  require(r > 0.0 && R > r && std::isfinite(R), "torus: radii must satisfy 0 < r < R");
  std::vector<Vec3> vertices;
  vertices.reserve(static_cast<std::size_t>(n_major) * n_minor);
  for (int i = 0; i < n_major; ++i) {
    const double u = kTwoPi * i / n_major;
    for (int j = 0; j < n_minor; ++j) {
      const double v = kTwoPi * j / n_minor;
      const double rho = R + r * std::cos(v);
      vertices.emplace_back(rho * std::cos(u), rho * std::sin(u), r * std::sin(v));
    }
  }
  auto id = [n_major, n_minor](int i, int j) { return (i % n_major) * n_minor + (j % n_minor); };
  std::vector<Eigen::Vector3i> faces;
  faces.reserve(2 * static_cast<std::size_t>(n_major) * n_minor);
  // d/du x d/dv is the outward normal of this parametrisation.
  for (int i = 0; i < n_major; ++i) {
    for (int j = 0; j < n_minor; ++j) {
      faces.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      faces.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  return from_lists(vertices, faces);
}

TriMesh jittered(TriMesh mesh, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  for (int i = 0; i < mesh.num_vertices(); ++i)
    for (int k = 0; k < 3; ++k) mesh.V(i, k) += noise(rng);
  return mesh;
}

}  // namespace ws::shapes
