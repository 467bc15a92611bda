// The jig (docs/method.md §10): a 3D-printable holder for the wire at its real size, so that a
// wire that reads from several sides can be bent and soldered against it. A base plate under the
// sculpture, straight posts rising along the up axis to support points on the wire, and on each
// post a clip that follows the wire for a short stretch with a groove of the wire's diameter plus
// a print clearance; the groove's mouth is narrower than the wire, so the wire snaps in. Fabricable
// wire art is held this way by Tojo, Shamir, Bickel and Umetani ("Fabricable 3D Wire Art",
// SIGGRAPH 2024); the supports here are chosen on the curve itself:
// - candidates every 1 mm of wire that bends gently enough for a clip to follow it. Where the
//   wire is within 53° of horizontal and a vertical post straight under the clip clears the rest
//   of the wire, an "under" clip: the post (a vertical frustum, thicker with height) stands under
//   the clip, whose mouth opens upwards. Elsewhere (steep or vertical wire, or wire below the
//   clip) a "side" clip: the post stands beside the wire, rises straight to the support's height
//   and a short horizontal arm, braced at 45° from the post below it, reaches to the clip, whose
//   groove follows the wire and whose mouth opens away from the arm; of the arm directions
//   around the wire the one that clears the rest of the wire best, with the shortest arm that
//   clears it. Post, arm, brace and clip keep post_clearance_mm from every other part of the wire;
// - a greedy walk along the closed wire picks the farthest candidate within span_mm of the last
//   support, from several starts, keeping the plan with the shortest largest gap and then the
//   fewest supports.
// The solid is (plate ∪ posts ∪ arms ∪ clip bodies) − grooves, made by corefinement (solids.h), so
// it is one closed, manifold solid without self-intersections. Units: mm, in the wire's
// coordinates.
#pragma once

#include <string>
#include <vector>

#include "wiresculpt/core/progress.h"
#include "wiresculpt/curve/bspline.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

struct JigOptions {
  double wire_mm = 1.628;           // wire diameter, > 0
  double clearance_mm = 0.2;        // groove diameter = wire_mm + this, >= 0
  double span_mm = 0.0;             // longest unsupported stretch; 0: default_span_mm()
  double bed_mm = 220.0;            // the printer's square bed side, > 0
  double post_clearance_mm = 2.0;   // posts, arms and clips keep this far from the wire's surface
  double plate_thickness_mm = 3.0;  // the base plate
  int segments = 16;                // around posts and grooves, >= 6

  // 25 wire diameters, at least 25 mm: stiffer wire spans further between clips.
  double default_span_mm() const;
  double span() const { return span_mm > 0.0 ? span_mm : default_span_mm(); }
  // Throws OptionError naming the params key ("jig-clearance-mm", "jig-span-mm", "jig-bed-mm").
  void validate() const;
};

enum class JigSupportKind {
  Under,  // post straight under the clip, mouth up
  Side,   // post beside the wire, a horizontal arm to the clip, mouth away from the arm
};
const char* jig_support_kind_name(JigSupportKind kind);  // "under", "side"

struct JigSupport {
  JigSupportKind kind = JigSupportKind::Under;
  double arc_mm = 0.0;        // where the clip's centre holds the wire, arc length from the start
  double grip_from_mm = 0.0;  // the stretch the clip's groove holds (may wrap past the start:
  double grip_to_mm = 0.0;    // from > to then)
  Vec3 point_mm = Vec3::Zero();     // the wire's centre at arc_mm
  Vec3 base_mm = Vec3::Zero();      // the foot of the post on the plate
  Vec3 post_top_mm = Vec3::Zero();  // the top of the post's axis
  Vec3 arm_end_mm = Vec3::Zero();   // side: where the arm enters the clip body (else the post top)
  Vec3 mouth = Vec3::Zero();        // the direction the clip's mouth opens at arc_mm (unit)
  double arm_mm = 0.0;              // side: the arm's length from the post's axis to the clip
  double post_height_mm = 0.0;
  double post_radius_base_mm = 0.0, post_radius_top_mm = 0.0;
  // The smallest gap between this post, arm or clip and the wire elsewhere (a side post: anywhere).
  double clearance_mm = 0.0;
};

// One printable part of a jig split to fit the bed (docs/method.md §10): a tile of the base plate
// with the posts and clips standing on it, keyed to its neighbours (a tab into a slot with the
// print clearance) and labelled.
struct JigPart {
  std::string label;         // "A", "B", ...: engraved in the plate
  bool label_on_top = true;  // else engraved, mirrored, on the underside (no room on top)
  TriMesh solid;             // closed, manifold, at single precision, in place in the assembly
  BoundingBox box;
  double volume_mm3 = 0.0;
  double label_mm3 = 0.0;     // the engraving's volume
  std::vector<int> supports;  // indices into Jig::supports
};

struct Jig {
  TriMesh solid;                      // the one solid (the whole, assembled), outward-oriented
  std::vector<JigSupport> supports;   // by arc length
  double largest_span_mm = 0.0;       // the longest arc between consecutive clip centres
  double largest_span_from_mm = 0.0;  // where it starts and ends, arc length from the start
  double largest_span_to_mm = 0.0;    // (to < from when it runs past the start)
  double span_limit_mm = 0.0;         // the span asked for (or its default)
  bool span_met() const { return largest_span_mm <= span_limit_mm + 1e-9; }
  double groove_diameter_mm = 0.0;
  double volume_mm3 = 0.0;
  BoundingBox box;
  Vec3 up = Vec3::UnitY();
  double footprint_mm[2] = {0.0, 0.0};  // the plate's sides
  bool fits_bed = false;                // both plate sides within bed_mm
  int parts = 1;                        // 1: `solid`; more: `pieces`
  std::vector<JigPart> pieces;          // when the whole does not fit the bed, the parts
  double key_clearance_mm3 = 0.0;       // plate volume the cuts and the keys' play take away
  std::vector<std::string> notes;       // what a maker should know (a span that could not be met)
};

// The jig for a closed wire in mm standing with `up` pointing up. When no place on the wire can
// take a clip the jig is empty (no supports, parts 0) and a note says why. Progress stage "jig".
// When the plate is larger than bed_mm it is cut into tiles (planes between the posts' feet, never
// through a post, arm or clip) that fit the bed with everything standing on them, as `pieces`.
// Throws OptionError for bad options, SolverError when a boolean fails or the plate cannot be cut.
Jig make_jig(const ClosedBSpline& wire_mm, const Vec3& up, const JigOptions& options,
             const Progress& progress = {});

}  // namespace ws
