#include "wiresculpt/mesh/creases.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "wiresculpt/core/parallel.h"

namespace ws {

Creases crease_edges(const TriMesh& mesh, const EdgeTopology& topo, const CreaseOptions& options) {
  Creases out;
  out.edge.assign(static_cast<std::size_t>(topo.num_edges()), 0);
  std::vector<char>& crease = out.edge;
  if (!(options.feature_angle < 180.0)) return out;
  const double cos_candidate = std::cos(options.feature_angle * M_PI / 180.0);
  const double cos_kept = std::cos(0.5 * options.feature_angle * M_PI / 180.0);
  const Eigen::MatrixX3d n = face_normals(mesh);
  auto valid = [&](int f) { return n.row(f).squaredNorm() > 0.5; };

  // Candidates, and how many of them and of all interior edges are shorter than twice the scale: a
  // longer edge is coarse at the working scale, its faces are the surface there, and it is a
  // crease when its faces say so.
  std::vector<int> candidates;
  std::size_t fine_interior = 0, fine_candidates = 0;
  for (int e = 0; e < topo.num_edges(); ++e) {
    if (topo.edge_face_count[e] != 2) continue;
    const bool fine = (mesh.vertex(topo.edges[e][0]) - mesh.vertex(topo.edges[e][1])).norm() <
                      2.0 * options.scale;
    fine_interior += fine;
    const int f0 = topo.edge_faces[e][0], f1 = topo.edge_faces[e][1];
    if (valid(f0) && valid(f1) && n.row(f0).dot(n.row(f1)) < cos_candidate) {
      if (fine) {
        candidates.push_back(e);
        ++fine_candidates;
      } else {
        crease[e] = 1;
      }
    }
  }
  out.noisy = fine_candidates >= kCreaseNoisyCount &&
              static_cast<double>(fine_candidates) >
                  kCreaseNoisyShare * static_cast<double>(fine_interior);
  if (!out.noisy) {
    for (int e : candidates) crease[e] = 1;
    return out;
  }

  const Eigen::VectorXd area = face_areas(mesh);
  Eigen::MatrixX3d centroid(mesh.num_faces(), 3);
  for (int f = 0; f < mesh.num_faces(); ++f)
    centroid.row(f) =
        (mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2))) / 3.0;
  const double scale2 = options.scale * options.scale;

  // The plane through one side's face corners (least squares, Eigen's direct 3x3 solver),
  // facing as that side's faces do.
  struct Side {
    Vec3 sum = Vec3::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    Vec3 facing = Vec3::Zero();
    int points = 0, faces = 0;
    void add(const TriMesh& m, int f, const Vec3& area_normal) {
      for (int k = 0; k < 3; ++k) {
        const Vec3 p = m.vertex(m.F(f, k));
        sum += p;
        outer += p * p.transpose();
      }
      points += 3;
      ++faces;
      facing += area_normal;
    }
    // The plane's normal, and whether the corners lie close to it: their spread across the
    // plane at most kCreaseFlatness of their spread along it.
    Vec3 normal(bool& flat) const {
      const Vec3 mean = sum / points;
      const Eigen::Matrix3d cov = outer / points - mean * mean.transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
      eig.computeDirect(cov);
      const Vec3 ev = eig.eigenvalues();  // ascending
      flat = ev[0] <= kCreaseFlatness * kCreaseFlatness * ev[1];
      Vec3 nrm = eig.eigenvectors().col(0);
      return nrm.dot(facing) < 0.0 ? Vec3(-nrm) : nrm;
    }
  };

  // One candidate: breadth-first over faces from its two faces, through manifold edges; `stamp`
  // marks the faces seen for candidate e.
  auto judge = [&](int e, std::vector<int>& stamp, std::vector<int>& queue) {
    const int f0 = topo.edge_faces[e][0], f1 = topo.edge_faces[e][1];
    const Vec3 a = mesh.vertex(topo.edges[e][0]), b = mesh.vertex(topo.edges[e][1]);
    const Vec3 mid = 0.5 * (a + b);
    const Vec3 along = (b - a).normalized();
    queue.clear();
    queue.push_back(f0);
    queue.push_back(f1);
    stamp[f0] = stamp[f1] = e;
    Vec3 mean_normal = area[f0] * Vec3(n.row(f0)) + area[f1] * Vec3(n.row(f1));
    for (std::size_t q = 0; q < queue.size() && queue.size() < kCreaseSideFaces; ++q) {
      const int f = queue[q];
      for (int k = 0; k < 3 && queue.size() < kCreaseSideFaces; ++k) {
        const int edge = topo.face_edges[f][k];
        if (topo.edge_face_count[edge] != 2) continue;
        const int g =
            topo.edge_faces[edge][0] == f ? topo.edge_faces[edge][1] : topo.edge_faces[edge][0];
        if (stamp[g] == e) continue;
        stamp[g] = e;
        const double d2 = (Vec3(centroid.row(g)) - mid).squaredNorm();
        if (d2 > scale2 && queue.size() >= kCreaseMinFaces) continue;
        queue.push_back(g);
        mean_normal += area[g] * Vec3(n.row(g));
      }
    }
    // The two sides: the faces on either side of the plane through the edge and the gathered
    // faces' mean normal (on a crease, the bisector of its two sides; in noise, the surface's
    // own normal), f0's side first.
    Vec3 w = mean_normal.cross(along);
    if (w.dot(Vec3(centroid.row(f0)) - mid) < 0.0) w = -w;
    Side side[2];
    for (int g : queue) {
      const double s = g == f0 ? 1.0 : g == f1 ? -1.0 : (Vec3(centroid.row(g)) - mid).dot(w);
      if (s != 0.0) side[s > 0.0 ? 0 : 1].add(mesh, g, area[g] * Vec3(n.row(g)));
    }
    // A side with only a few faces: the split follows the noise, not the surface.
    if (std::min(side[0].faces, side[1].faces) < kCreaseMinSideFaces) return false;
    bool flat0 = false, flat1 = false;
    const Vec3 s0 = side[0].normal(flat0), s1 = side[1].normal(flat1);
    // A side the noise makes as thick as it is wide has no plane to compare.
    return flat0 && flat1 && s0.dot(s1) < cos_kept;
  };

  // Contiguous runs of candidates, each with its own marks, written by index.
  const int runs = std::min(static_cast<int>(candidates.size()), 2 * resolve_threads(0));
  parallel_for(runs, 0, [&](int r) {
    std::vector<int> stamp(static_cast<std::size_t>(mesh.num_faces()), -1);
    std::vector<int> queue;
    queue.reserve(4 * kCreaseSideFaces);
    const std::size_t from = candidates.size() * r / runs, to = candidates.size() * (r + 1) / runs;
    for (std::size_t i = from; i < to; ++i)
      crease[candidates[i]] = judge(candidates[i], stamp, queue);
  });
  return out;
}

}  // namespace ws
