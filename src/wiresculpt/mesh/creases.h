// Creases: the edges where the surface turns sharply, judged at the scale the working mesh is
// made at, so that a scan's noise (neighbouring faces tilted every which way) is not taken for a
// sharp edge (docs/method.md §1).
#pragma once

#include <cstddef>
#include <vector>

#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

struct CreaseOptions {
  // Degrees: an edge is a crease candidate when its two faces' normals differ by at least this.
  double feature_angle = 60.0;
  // The scale of the test, in the mesh's units (the working mesh's edge length). It applies to
  // candidates shorter than 2 `scale` ("short") on a noisy mesh only: one with at least
  // kCreaseNoisyCount short candidates, more than kCreaseNoisyShare of its short interior edges
  // (the shared models have under 1.3%, or fewer than 10 short candidates; noise of a tenth of
  // an edge length 4-5%, of a fifth or more 5-50%); every other candidate is a crease, as with
  // 0. A longer edge's faces are the surface at the working scale, so a coarse model's creases
  // stand however many there are, and a fine model's sharp edges are lines, a small share of
  // its edges. On a noisy mesh, the faces around a
  // candidate are gathered in rings from the edge (those within `scale` of its midpoint, at
  // least kCreaseMinFaces and at most kCreaseSideFaces), split into its two sides by the plane
  // through the edge and their mean normal, and a plane is fitted to each side's face corners
  // (corners, not face normals: noise tilts small faces a lot but moves their corners little).
  // The candidate is kept when both sides have kCreaseMinSideFaces faces or more, both are flat
  // (the corners' spread across the plane at most kCreaseFlatness of their spread along it)
  // and the two planes differ by at least half the feature angle. 0 keeps every candidate.
  double scale = 0.0;
};

inline constexpr double kCreaseNoisyShare = 0.02;
inline constexpr std::size_t kCreaseNoisyCount = 100;
inline constexpr std::size_t kCreaseMinFaces = 48;
inline constexpr int kCreaseMinSideFaces = 12;
inline constexpr double kCreaseFlatness = 0.3;
inline constexpr std::size_t kCreaseSideFaces = 96;

struct Creases {
  // Per edge of the topology: 1 where it is a crease. Boundary and non-manifold edges, and
  // edges next to a degenerate face, are never creases (callers treat those on their own).
  std::vector<char> edge;
  // The mesh is noisy at this scale (CreaseOptions::scale).
  bool noisy = false;
};

// The creases of `mesh`, with `topo` built on it.
Creases crease_edges(const TriMesh& mesh, const EdgeTopology& topo, const CreaseOptions& options);

}  // namespace ws
