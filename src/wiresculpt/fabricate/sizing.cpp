#include "wiresculpt/fabricate/sizing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/golden.h"

namespace ws {
namespace {

constexpr int kMinAwg = -3;
constexpr int kMaxAwg = 40;

// The parameter in [a, b] where f is largest (f unimodal there).
template <typename F>
double golden_max(F f, double a, double b) {
  return golden_section_max(f, a, b, 80, 1e-13);
}

// Largest value of dot(C(t), u) over the curve: the best sample, refined within one sample step.
double max_along(const ClosedBSpline& s, const Vec3& u, int per) {
  const int m = s.num_spans() * per;
  const double h = 1.0 / per;
  auto f = [&](double t) { return s.evaluate(t).dot(u); };
  int best = 0;
  double best_f = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < m; ++k) {
    const double fk = f(k * h);
    if (fk > best_f) {
      best_f = fk;
      best = k;
    }
  }
  const double t = golden_max(f, (best - 1) * h, (best + 1) * h);
  return std::max(best_f, f(t));
}

}  // namespace

const std::vector<WireGauge>& awg_table() {
  static const std::vector<WireGauge> table = [] {
    std::vector<WireGauge> out;
    for (int n = kMinAwg; n <= kMaxAwg; ++n) {
      out.push_back({n, 0.127 * std::pow(92.0, (36.0 - n) / 39.0)});
    }
    return out;
  }();
  return table;
}

double awg_diameter_mm(int awg) {
  if (awg < kMinAwg || awg > kMaxAwg) {
    throw OptionError("gauge: AWG " + std::to_string(awg) + " is not in the table (" +
                      std::to_string(kMinAwg) + " = 4/0 .. " + std::to_string(kMaxAwg) + ")");
  }
  return awg_table()[static_cast<size_t>(awg - kMinAwg)].diameter_mm;
}

Eigen::Vector2d curve_range_along(const ClosedBSpline& spline, const Vec3& direction,
                                  int samples_per_span) {
  spline.validate();
  const double len = direction.norm();
  if (!std::isfinite(len) || len == 0.0) {
    throw OptionError("curve_range_along: direction must be a nonzero finite vector");
  }
  const Vec3 u = direction / len;
  const int per = std::max(samples_per_span, 4);
  return {-max_along(spline, -u, per), max_along(spline, u, per)};
}

CurveBox curve_bounding_box(const ClosedBSpline& spline, int samples_per_span) {
  CurveBox box;
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector2d r = curve_range_along(spline, Vec3::Unit(a), samples_per_span);
    box.min[a] = r[0];
    box.max[a] = r[1];
  }
  return box;
}

void SizeSpec::validate() const {
  if (!std::isfinite(mm) || mm <= 0.0) {
    throw OptionError("size: the sculpture's size in mm must be positive, got " +
                      std::to_string(mm));
  }
  if (!up.allFinite() || up.norm() == 0.0) {
    throw OptionError("size: the up direction must be a nonzero finite vector");
  }
}

ScaledWire scale_to_size(const ClosedBSpline& model_units, const SizeSpec& spec) {
  spec.validate();
  model_units.validate();
  const CurveBox box = curve_bounding_box(model_units);
  double extent = 0.0;
  if (spec.kind == SizeSpec::Kind::kScale) {
    extent = 1.0;  // scale = spec.mm
  } else if (spec.kind == SizeSpec::Kind::kLongestSide) {
    extent = box.extent().maxCoeff();
  } else {
    const Eigen::Vector2d r = curve_range_along(model_units, spec.up);
    extent = r[1] - r[0];
  }
  if (!(extent > 0.0)) {
    throw OptionError(std::string("size: the curve has no extent ") +
                      (spec.kind == SizeSpec::Kind::kHeight ? "along the up direction" : "at all") +
                      ", so it cannot be scaled to a size");
  }
  ScaledWire out;
  out.scale = spec.mm / extent;
  out.translation = -out.scale * box.min;
  Eigen::MatrixX3d P = out.scale * model_units.control_points;
  P.rowwise() += out.translation.transpose();
  out.spline_mm = make_closed_bspline(std::move(P));
  return out;
}

}  // namespace ws
