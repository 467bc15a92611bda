// Closed triangle meshes as solids: union and difference by corefinement, and the checks a
// printable solid must pass (closed, outward, free of self-intersections), through CGAL's Polygon
// Mesh Processing package (Loriot, Rouxel-Labbé, Tournois, Yaz: "Polygon Mesh Processing", CGAL
// User and Reference Manual, 5.5). CGAL stays inside solids.cpp; this header is all callers see.
// Inputs must be closed, outward-oriented and free of self-intersections themselves.
#pragma once

#include <span>
#include <string>

#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

struct SolidCheck {
  bool closed = false;            // no boundary edge (every edge on two faces)
  bool manifold = false;          // no vertex whose faces form more than one fan
  bool outward = false;           // normals point out (positive volume)
  bool self_intersecting = true;  // two faces cross (or touch away from shared elements)
  int degenerate_faces = 0;       // faces of zero area (collinear corners)
  int components = 0;             // connected components of faces
  double volume = 0.0;            // enclosed volume, in the mesh's units cubed
  bool valid() const {
    return closed && manifold && outward && !self_intersecting && degenerate_faces == 0;
  }
  std::string problem() const;  // "" when valid, else what is wrong, for messages
};

// The checks above. An empty mesh is not closed.
SolidCheck check_solid(const TriMesh& mesh);

// The union of solids. Parts whose bounding boxes are apart are gathered into one mesh without a
// boolean (they cannot meet), so n disjoint parts cost one corefinement, not n. Throws SolverError
// when CGAL fails or cannot make a manifold result (for inputs that are not valid solids; an
// input that intersects itself may also keep corefinement from finishing: callers check the
// pieces they build with check_solid first).
TriMesh solid_union(std::span<const TriMesh> parts);
// a minus b. Throws SolverError as solid_union.
TriMesh solid_difference(const TriMesh& a, const TriMesh& b);

// The solid as an STL file keeps it: every vertex rounded to single precision, corners that round
// to the same point welded, as a reader of the file does. Corefinement leaves edges a few
// nanometres long and faces thinner than that; rounding them would fold or pinch the surface, so
// first edges shorter than min_edge_mm are collapsed and needles and caps (faces with an angle
// within a degree of 180°) removed (PMP's remove_almost_degenerate_faces), and the rounded
// result is checked as check_solid does. Throws SolverError when no valid solid comes out (the
// caller must not write a broken file). See docs/method.md §10.
TriMesh float_safe_solid(const TriMesh& solid, double min_edge_mm = 1e-3);

// Vertices with bitwise equal coordinates merged into one (faces kept, indices remapped).
TriMesh weld_equal_vertices(const TriMesh& mesh);

// The meshes side by side in one (vertex and face arrays appended, indices shifted).
TriMesh concatenate_meshes(std::span<const TriMesh> parts);

}  // namespace ws
