// Procedural test shapes with known geometry, for tests, benchmarks and examples.
#pragma once

#include "wiresculpt/mesh/tri_mesh.h"

namespace ws::shapes {

// Unit-radius icosphere (subdivided icosahedron, vertices projected on the sphere), radius r.
// subdivisions = 5 gives 10242 vertices.
TriMesh icosphere(int subdivisions, double radius = 1.0);

// Flat disk of radius r in the z = 0 plane, triangulated in `rings` concentric rings.
TriMesh disk(int rings, double radius = 1.0);

// Open cylinder (tube) along z from 0 to length with `rings` rings of `segments` vertices.
TriMesh tube(int rings, int segments, double radius, double length);

// Torus around z: major radius R, minor radius r, n_major x n_minor vertices.
TriMesh torus(int n_major, int n_minor, double R, double r);

// Loop-style midpoint subdivision without smoothing (each triangle into 4); positions unchanged.
TriMesh subdivide_midpoint(const TriMesh& mesh);

// `mesh` with every vertex moved by a normally distributed offset of standard deviation `sigma`
// per axis: a scan's noise. The same seed gives the same mesh.
TriMesh jittered(TriMesh mesh, double sigma, unsigned seed = 1);

}  // namespace ws::shapes
