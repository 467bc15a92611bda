// Real size for fabrication (docs/method.md §10): wire gauges and scaling the wire curve to the
// sculpture's size in millimetres. Every length in src/wiresculpt/fabricate/ is in mm.
//
// American Wire Gauge (ASTM B258, "Standard Specification for Standard Nominal Diameters and
// Cross-Sectional Areas of AWG Sizes of Solid Round Wires Used as Electrical Conductors"): the
// diameter of gauge n is
//   d(n) = 0.127 mm · 92^((36 − n) / 39),
// so AWG 36 is 0.005 in = 0.127 mm, AWG 0000 (n = −3) is 0.46 in, and every 6 gauges halve the
// diameter (very nearly). The table is computed from this formula, not typed in.
//
// Scaling: the sculpture's size is the extent of the curve itself (not of its control points,
// which lie outside the curve where it bends). The curve is sampled densely and the extreme
// samples are refined to the curve's true extremes, so the size is exact to ~1e-12 relative.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "wiresculpt/curve/bspline.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

struct WireGauge {
  int awg = 0;  // gauge number; 0 is "1/0" in some tables, −1 is 2/0, … −3 is 4/0
  double diameter_mm = 0.0;  // d(awg) from the formula above
};

// AWG −3 (4/0) .. 40, in increasing gauge number (decreasing diameter).
const std::vector<WireGauge>& awg_table();

// The diameter of a gauge in the table, in mm. Throws OptionError for a gauge outside −3..40.
double awg_diameter_mm(int awg);

// A default minimum bend radius, measured to the wire's centre line, as a multiple of the wire's
// diameter: 2·d (an inside radius of 1.5·d), a common rule of thumb for bending solid metal wire
// by hand or with round-nose pliers without kinking or cracking it.
inline constexpr double kDefaultMinBendRadiusFactor = 2.0;

// The axis-aligned bounding box of the curve (not of its control points), in the curve's units.
struct CurveBox {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
  Vec3 extent() const { return max - min; }
};

// The bounding box of the curve: the curve is sampled `samples_per_span` times per span and each
// extreme sample refined to the extreme of the curve by golden-section search.
CurveBox curve_bounding_box(const ClosedBSpline& spline, int samples_per_span = 64);

// The smallest and largest value of dot(C(t), direction) over the curve (direction normalised
// here; throws OptionError when it is zero or not finite), refined as above.
Eigen::Vector2d curve_range_along(const ClosedBSpline& spline, const Vec3& direction,
                                  int samples_per_span = 64);

struct SizeSpec {
  enum class Kind {
    kLongestSide,  // the largest extent of the curve's axis-aligned bounding box
    kHeight,       // the extent of the curve along `up`
    kScale,        // no size: `mm` is the scale itself, mm per unit of the curve (1: already mm)
  };
  Kind kind = Kind::kLongestSide;
  double mm = 0.0;          // the size wanted, in mm (kScale: mm per curve unit), > 0
  Vec3 up = Vec3::UnitY();  // the height direction (normalised here), used by kHeight only

  // Throws OptionError naming the option when mm is not positive and finite, or up is zero or not
  // finite.
  void validate() const;
};

struct ScaledWire {
  // The curve in mm: control points P_mm = scale · P + translation, so that the curve's bounding
  // box (as curve_bounding_box computes it) has its min corner at the origin.
  ClosedBSpline spline_mm;
  double scale = 1.0;               // mm per model unit
  Vec3 translation = Vec3::Zero();  // in mm, added after scaling
};

// Scales the curve (in model units) to the given size. The parameterisation is unchanged (t on
// the scaled curve is the same point as t on the input). Throws OptionError for a bad spec or a
// curve with zero extent in the measured direction.
ScaledWire scale_to_size(const ClosedBSpline& model_units, const SizeSpec& spec);

}  // namespace ws
