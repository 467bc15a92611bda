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
  // candidates shorter than 2 `scale` on a noisy mesh only: one where more than
  // kCreaseNoisyShare of the interior edges shorter than 2 `scale` are candidates (clean models
  // have 0-2.2%, noise of a sixth of an edge length or more 8-50%); every other candidate is a
  // crease, as with 0 (a longer edge's faces are the surface at the working scale, so a coarse
  // model's creases stand however many there are). On a noisy mesh, the faces around a
  // candidate are gathered in rings from the edge (those within `scale` of its midpoint, at
  // least kCreaseMinFaces and at most kCreaseSideFaces), split into its two sides by the plane
  // through the edge and their mean normal, and a plane is fitted to each side's face corners
  // (corners, not face normals: noise tilts small faces a lot but moves their corners little).
  // The candidate is kept when both sides have kCreaseMinSideFaces faces or more, both are flat
  // (the corners' spread across the plane at most kCreaseFlatness of their spread along it)
  // and the two planes differ by at least half the feature angle. 0 keeps every candidate.
  double scale = 0.0;
};

inline constexpr double kCreaseNoisyShare = 0.05;
inline constexpr std::size_t kCreaseMinFaces = 48;
inline constexpr int kCreaseMinSideFaces = 12;
inline constexpr double kCreaseFlatness = 0.3;
inline constexpr std::size_t kCreaseSideFaces = 96;

struct Creases {
  // Per edge of the topology: 1 where it is a crease. Boundary and non-manifold edges, and
  // edges next to a degenerate face, are never creases (callers treat those on their own).
  std::vector<char> edge;
  // More than kCreaseNoisyShare of the interior edges shorter than 2 `scale` were candidates.
  bool noisy = false;
};

// The creases of `mesh`, with `topo` built on it.
Creases crease_edges(const TriMesh& mesh, const EdgeTopology& topo, const CreaseOptions& options);

}  // namespace ws
