// Procedural animals and figures for the landmark and view tests: unions of round cones (a
// segment whose radius varies linearly from one end to the other) blended smoothly, meshed by
// marching tetrahedra and remeshed into a working mesh as the pipeline does. Each shape knows
// where its extremities are (the tips of its limbs, ears, tails), so a test can check that the
// landmark sites find them, and how a person would look at it (its profile or its front).
#pragma once

#include <string>
#include <vector>

#include "wiresculpt/mesh/tri_mesh.h"

namespace ws::test {

// A round cone: the points within radius ra + t (rb - ra) of a + t (b - a), t in [0, 1].
struct RoundCone {
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();
  double ra = 0.1, rb = 0.1;
};

struct ImplicitShape {
  std::vector<RoundCone> parts;
  double blend = 0.05;  // smooth-union width, in the model's units (0: a plain union)
  // Named tips: points a site should be near, in the model's units (on or just inside the
  // surface; tests use a tolerance relative to the diagonal).
  std::vector<std::pair<std::string, Vec3>> tips;
};

// The shape's signed distance estimate at p (negative inside).
double implicit_value(const ImplicitShape& shape, const Vec3& p);

// Marching tetrahedra on a grid of cubes of side `cell` over the shape's bounding box (plus a
// margin), faces wound counter-clockwise seen from outside, then the default working mesh
// (make_working_mesh) of the result.
TriMesh mesh_implicit(const ImplicitShape& shape, double cell);

// Shapes, y up. Lengths in arbitrary units, the bodies about 2-3 units long.
// A four-legged animal standing, head toward +x: body, neck and head, two ears, a snout, a tail,
// four legs of radius `leg_radius` (0.12 is sturdy, 0.05 spindly).
ImplicitShape quadruped(double leg_radius = 0.12, double ear_length = 0.25);
// A person standing, facing +z: legs with feet, torso, head, arms hanging beside the body with
// a gap of `arm_gap` between the hand and the hip (0: touching).
ImplicitShape standing_figure(double arm_gap = 0.08, double arm_radius = 0.07);
// An animal sitting upright, facing +z: haunches on the ground, front legs straight down, the hind
// feet forward beside the front paws, short ears of length `ear_length`, a tail lying on the
// ground.
ImplicitShape sitting_animal(double ear_length = 0.18);
// A fish swimming toward +z: a flattened body, a tail fin of two lobes, a dorsal fin and two
// pectoral fins.
ImplicitShape fish();

}  // namespace ws::test
