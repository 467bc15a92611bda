#include "wiresculpt/pipeline/fabricate.h"

#include <cmath>
#include <limits>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/format.h"
#include "wiresculpt/curve/tube.h"

namespace ws {

double FabricateOptions::min_bend_radius() const {
  return min_bend_radius_mm > 0.0 ? min_bend_radius_mm : kDefaultMinBendRadiusFactor * wire_mm;
}

void FabricateOptions::validate() const {
  size.validate();
  if (!(std::isfinite(wire_mm) && wire_mm > 0.0))
    throw OptionError("wire-mm", "wire-mm must be > 0, got " + format_shortest(wire_mm));
  if (!(std::isfinite(min_bend_radius_mm) && min_bend_radius_mm >= 0.0))
    throw OptionError("min-bend-radius-mm",
                      "min-bend-radius-mm must be >= 0 (0: 2 x the wire diameter), got " +
                          format_shortest(min_bend_radius_mm));
  if (!(std::isfinite(allowance_mm) && allowance_mm >= 0.0))
    throw OptionError("allowance-mm",
                      "allowance-mm must be >= 0, got " + format_shortest(allowance_mm));
  if (!(relax_max_displacement_mm >= 0.0))
    throw OptionError("relax-max-move-mm", "relax-max-move-mm must be >= 0, got " +
                                               format_shortest(relax_max_displacement_mm));
  if (tube_sides < 3 || tube_sides > 1024)
    throw OptionError("tube-sides",
                      "tube-sides must be in [3, 1024], got " + std::to_string(tube_sides));
  bends.validate();
}

Fabrication fabricate_wire(const ClosedBSpline& model_units, const FabricateOptions& options,
                           const Progress& progress) {
  options.validate();
  model_units.validate();
  Fabrication f;
  progress.report("scale", 0.0);
  const ScaledWire scaled = scale_to_size(model_units, options.size);
  f.scale = scaled.scale;
  f.translation_mm = scaled.translation;
  f.wire_mm = scaled.spline_mm;
  progress.check_cancel();

  const double r_min = options.min_bend_radius();
  if (options.relax_bends) {
    progress.report("relax", 0.0);
    RelaxOptions ro;
    ro.min_bend_radius_mm = r_min;
    ro.max_displacement_mm = options.relax_max_displacement_mm;
    f.relax = relax_bends(f.wire_mm, ro);
    f.wire_mm = f.relax.spline;
    f.relaxed = true;
    progress.report("relax", 1.0);
    progress.check_cancel();
  }

  progress.report("tight spots", 0.0);
  f.tight_spots = find_tight_spots(f.wire_mm, r_min);
  f.min_bend_radius_found_mm = min_bend_radius(f.wire_mm);
  f.wire_length_mm = f.wire_mm.length();
  f.cut_length_mm = f.wire_length_mm + options.allowance_mm;
  f.size_mm = curve_bounding_box(f.wire_mm).extent();
  progress.check_cancel();

  progress.report("contacts", 0.0);
  ContactOptions co;
  co.diameter_mm = options.wire_mm;
  f.contacts = find_contacts(f.wire_mm, co);
  progress.check_cancel();

  progress.report("bends", 0.0);
  f.bends = plan_bends(f.wire_mm, options.bends);
  progress.check_cancel();

  progress.report("tube", 0.0);
  f.tube = make_tube(f.wire_mm, 0.5 * options.wire_mm, options.tube_sides);
  progress.report("tube", 1.0);
  return f;
}

}  // namespace ws
