// Making a chosen wire (docs/method.md §10): the candidate's spline scaled to the sculpture's real
// size, optionally relaxed where it bends tighter than the wire allows, and everything a maker
// needs computed from it: length to cut, tight spots, contacts, the bend list and the tube mesh.
// Files are written by the front end (the CLI's `fabricate`) from this result. Units: mm.
#pragma once

#include <string>
#include <vector>

#include "wiresculpt/core/progress.h"
#include "wiresculpt/curve/bspline.h"
#include "wiresculpt/fabricate/bends.h"
#include "wiresculpt/fabricate/contacts.h"
#include "wiresculpt/fabricate/relax.h"
#include "wiresculpt/fabricate/sizing.h"
#include "wiresculpt/fabricate/tight_spots.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

struct FabricateOptions {
  SizeSpec size{SizeSpec::Kind::kLongestSide, 200.0, Vec3::UnitY()};  // the sculpture's size
  double wire_mm = 1.628;  // wire diameter (AWG 14 by default)
  // Smallest bend radius the wire takes (to its centre line), mm; 0: kDefaultMinBendRadiusFactor
  // (2) times the diameter.
  double min_bend_radius_mm = 0.0;
  double allowance_mm = 20.0;  // extra wire at the ends, added to the length to cut, >= 0
  BendOptions bends;           // tolerance of the feeds and the largest bend
  bool relax_bends = false;    // smooth tight bends until they meet the minimum radius
  // How far relaxing may move the wire, mm; 0: 3 x the minimum bend radius.
  double relax_max_displacement_mm = 0.0;
  int tube_sides = 24;  // vertices around the tube, >= 3

  double min_bend_radius() const;  // the option, or its default
  void validate() const;           // throws OptionError naming the option
};

struct Fabrication {
  double scale = 1.0;                  // mm per model unit
  Vec3 translation_mm = Vec3::Zero();  // wire_mm = scale * model + translation_mm (before relaxing)
  ClosedBSpline wire_mm;               // the wire at size (relaxed when asked)
  bool relaxed = false;                // relax_bends was asked
  RelaxResult relax;                   // when relaxed
  std::vector<TightSpot> tight_spots;  // of wire_mm, at the minimum bend radius
  std::vector<Contact> contacts;
  BendPlan bends;
  TriMesh tube;
  double wire_length_mm = 0.0;            // the spline's length
  double cut_length_mm = 0.0;             // wire_length_mm + allowance_mm
  double min_bend_radius_found_mm = 0.0;  // 1 / the largest curvature of wire_mm
  Vec3 size_mm = Vec3::Zero();            // the wire's bounding box extents
};

// Everything above for one wire given in model units. Progress stages "scale", "relax",
// "tight spots", "contacts", "bends", "tube". Throws OptionError for bad options.
Fabrication fabricate_wire(const ClosedBSpline& model_units, const FabricateOptions& options,
                           const Progress& progress = {});

}  // namespace ws
