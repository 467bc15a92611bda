#include "wiresculpt/fabricate/relax.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "wiresculpt/core/error.h"

namespace ws {

void RelaxOptions::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw OptionError("relax: " + what);
  };
  require(std::isfinite(min_bend_radius_mm) && min_bend_radius_mm > 0.0,
          "min_bend_radius_mm must be positive, got " + std::to_string(min_bend_radius_mm));
  require(max_iterations >= 1,
          "max_iterations must be >= 1, got " + std::to_string(max_iterations));
  require(!std::isnan(max_displacement_mm) && max_displacement_mm >= 0.0,
          "max_displacement_mm must be >= 0 (0: 3 x min_bend_radius_mm), got " +
              std::to_string(max_displacement_mm));
}

namespace {

constexpr double kMargin = 1.002;  // relax to a slightly larger radius than asked for
// μ = kMuLargest · kMuFactor^−k, k = 0 .. kSmoothingSteps − 2, then μ = 0. μ is relative to the
// bending term, whose matrix has diagonal 6: at μ = 1000 a feature barely moves, at 1e-4 the
// window is nearly the fairest polygon.
constexpr int kSmoothingSteps = 17;
constexpr double kMuLargest = 1000.0;
constexpr double kMuFactor = 3.1622776601683795;  // √10
constexpr double kMinSpeedFraction = 0.1;         // of the mean speed L / n, on the window's spans

struct Window {
  int first;  // index of the first control point (in [0, n))
  int size;   // number of control points, <= n − 4
};

int wrap(int i, int n) { return ((i % n) + n) % n; }

// The smoothed window: minimises Σ |P_{c−1} − 2 P_c + P_{c+1}|² + μ Σ |P_i − P_i^current|² over
// the window's points, with the two points beyond either end fixed; μ = 0 is the fairest polygon.
class WindowSmoother {
 public:
  WindowSmoother(const Eigen::MatrixX3d& P, const Window& w) : w_(w) {
    const int n = static_cast<int>(P.rows());
    const int m = w.size;
    auto point = [&](int local) { return P.row(wrap(w.first + local, n)); };
    std::vector<Eigen::Triplet<double>> trip;
    Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(m + 2, 3);
    for (int c = -1; c <= m; ++c) {
      const int row = c + 1;
      const int cols[3] = {c - 1, c, c + 1};
      const double coef[3] = {1.0, -2.0, 1.0};
      for (int k = 0; k < 3; ++k) {
        if (cols[k] >= 0 && cols[k] < m) {
          trip.emplace_back(row, cols[k], coef[k]);
        } else {
          rhs.row(row) -= coef[k] * point(cols[k]);
        }
      }
    }
    Eigen::SparseMatrix<double> D(m + 2, m);
    D.setFromTriplets(trip.begin(), trip.end());
    DtD_ = D.transpose() * D;
    Dtb_ = D.transpose() * rhs;
    current_.resize(m, 3);
    for (int k = 0; k < m; ++k) current_.row(k) = point(k);
  }

  Eigen::MatrixX3d solve(double mu) const {
    Eigen::SparseMatrix<double> A = DtD_;
    for (int k = 0; k < A.rows(); ++k) A.coeffRef(k, k) += mu;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
    if (solver.info() != Eigen::Success) throw SolverError("relax: smoothing solve failed");
    Eigen::MatrixX3d out = solver.solve(Dtb_ + mu * current_);
    if (!out.allFinite()) throw SolverError("relax: smoothing gave a non-finite point");
    return out;
  }

 private:
  Window w_;
  Eigen::SparseMatrix<double> DtD_;
  Eigen::MatrixX3d Dtb_, current_;
};

// The smallest |C'| on 8 samples per span of `count` spans from span `first` (mod n).
double min_speed(const ClosedBSpline& s, int first, int count) {
  const int n = s.num_spans();
  double out = std::numeric_limits<double>::infinity();
  for (int k = 0; k < count; ++k) {
    const int span = wrap(first + k, n);
    for (int j = 0; j < 8; ++j) out = std::min(out, s.derivative(span + j / 8.0, 1).norm());
  }
  return out;
}

// The largest curvature on 32 samples per span of `count` spans from span `first` (mod n).
double max_curvature_on(const ClosedBSpline& s, int first, int count) {
  const int n = s.num_spans();
  double out = 0.0;
  for (int k = 0; k < std::min(count, n); ++k) {
    const int span = wrap(first + k, n);
    for (int j = 0; j < 32; ++j) out = std::max(out, s.curvature(span + j / 32.0));
  }
  return out;
}

}  // namespace

namespace {

// What every window of one relaxation shares.
struct RelaxSetting {
  const Eigen::MatrixX3d& P0;  // the control points before any change
  int n = 0;
  double limit = 0.0;       // no control point moves farther than this (mm)
  double target = 0.0;      // the radius relaxed to: a margin above the minimum (mm)
  double mean_speed = 0.0;  // mean arc length per control point
  int max_window = 1;
};

// The control points a spot's window moves, the spans that must open (its own, one more either
// side) and every span one of the window's points shapes.
struct SpotWindow {
  Window w;
  int core_first = 0, core_count = 0;
  int all_first = 0, all_count = 0;
};

// The run's control points plus `margin` either side; at most max_window points, centred on the
// run's peak.
SpotWindow spot_window(const TightSpot& spot, int margin, const RelaxSetting& r) {
  int first = static_cast<int>(std::floor(spot.t_start)) - margin;
  int last_span = static_cast<int>(std::floor(spot.t_end));
  if (spot.t_end < spot.t_start) last_span += r.n;  // through the seam
  int last = last_span + 3 + margin;
  if (last - first + 1 > r.max_window) {
    first = static_cast<int>(std::floor(spot.t_peak)) + 2 - r.max_window / 2;
    last = first + r.max_window - 1;
  }
  SpotWindow sw;
  sw.w = Window{wrap(first, r.n), last - first + 1};
  sw.core_first = static_cast<int>(std::floor(spot.t_start)) - 1;
  sw.core_count = last_span - sw.core_first + 2;
  sw.all_first = first - 3;
  sw.all_count = sw.w.size + 3;
  return sw;
}

void clamp_to_limit(Eigen::MatrixX3d& Q, const Window& w, const RelaxSetting& r) {
  for (int k = 0; k < w.size; ++k) {
    const int i = wrap(w.first + k, r.n);
    const Vec3 moved = (Q.row(i) - r.P0.row(i)).transpose();
    const double len = moved.norm();
    if (len > r.limit) Q.row(i) = r.P0.row(i) + (moved * (r.limit / len)).transpose();
  }
}

// Relaxes one spot of `current` (the curve of P) in P: the least smoothing (largest μ) of its
// window that opens the spot without tightening the window's other spans beyond what they were
// or the target; failing that, the one that lowers its tightest curvature most, if any does;
// failing that, no change. Returns whether the spot opened.
bool relax_spot(Eigen::MatrixX3d& P, const ClosedBSpline& current, const TightSpot& spot,
                int margin, const RelaxSetting& r) {
  const SpotWindow sw = spot_window(spot, margin, r);
  const double core_before = max_curvature_on(current, sw.core_first, sw.core_count);
  const double allowed =
      (1.0 + 1e-6) *
      std::max(max_curvature_on(current, sw.all_first, sw.all_count), 1.0 / r.target);
  const WindowSmoother smoother(P, sw.w);
  Eigen::MatrixX3d best = P;
  double best_core = core_before;
  bool solved = false;
  for (int step = 0; step < kSmoothingSteps && !solved; ++step) {
    const double mu = step + 1 == kSmoothingSteps ? 0.0 : kMuLargest * std::pow(kMuFactor, -step);
    const Eigen::MatrixX3d F = smoother.solve(mu);
    Eigen::MatrixX3d Q = P;
    for (int k = 0; k < sw.w.size; ++k) Q.row(wrap(sw.w.first + k, r.n)) = F.row(k);
    clamp_to_limit(Q, sw.w, r);
    const ClosedBSpline trial = make_closed_bspline(Q);
    // Smoothing that nearly stops the curve (a cusp forming) is no relaxation.
    if (min_speed(trial, sw.all_first, sw.all_count) < kMinSpeedFraction * r.mean_speed) break;
    if (max_curvature_on(trial, sw.all_first, sw.all_count) > allowed) continue;
    const double core = max_curvature_on(trial, sw.core_first, sw.core_count);
    if (core * r.target <= 1.0) {
      solved = true;
    } else if (!(core < (1.0 - 1e-3) * best_core)) {
      continue;
    }
    best = std::move(Q);
    best_core = core;
  }
  P = std::move(best);
  return solved;
}

}  // namespace

RelaxResult relax_bends(const ClosedBSpline& mm, const RelaxOptions& options) {
  options.validate();
  mm.validate();
  const int n = mm.num_control_points();
  const Eigen::MatrixX3d P0 = mm.control_points;
  const double spacing = mm.length() / n;  // mean arc length per control point = mean speed
  // Windows of at most half the curve: their fixed ends then stay apart, so the fair fill between
  // them cannot fold back on itself.
  const RelaxSetting r{P0,
                       n,
                       options.max_displacement_mm > 0.0 ? options.max_displacement_mm
                                                         : 3.0 * options.min_bend_radius_mm,
                       kMargin * options.min_bend_radius_mm,
                       spacing,
                       std::max(1, n / 2)};
  int margin =
      static_cast<int>(std::ceil(std::numbers::pi * options.min_bend_radius_mm / spacing)) + 1;
  Eigen::MatrixX3d P = P0;
  RelaxResult result;
  result.displacement_limit_mm = r.limit;
  ClosedBSpline current = mm;
  for (int round = 0; round < options.max_iterations && n > 4; ++round) {
    const std::vector<TightSpot> spots = find_tight_runs(current, r.target);
    if (spots.empty()) break;
    result.iterations = round + 1;
    // One window per spot, in turn: each sees the points the previous ones moved.
    bool grow = false;
    const Eigen::MatrixX3d before = P;
    for (const TightSpot& spot : spots) {
      if (!relax_spot(P, current, spot, margin, r)) grow = true;
      current = make_closed_bspline(P);
    }
    // Nothing moved (every point in the windows is held at the displacement limit) and the
    // windows cannot grow any more: more rounds would not change anything.
    const bool moved = (P - before).cwiseAbs().maxCoeff() > 1e-12 * spacing;
    if (!moved && (!grow || margin >= r.max_window)) break;
    if (grow) margin = static_cast<int>(std::ceil(1.5 * margin)) + 1;
  }
  result.spline = current;
  result.remaining = find_tight_spots(current, options.min_bend_radius_mm);
  for (int i = 0; i < n; ++i) {
    if ((P.row(i) - P0.row(i)).squaredNorm() > 0.0) ++result.moved_control_points;
  }
  constexpr int kSamples = 16;
  for (int k = 0; k < n * kSamples; ++k) {
    const double t = static_cast<double>(k) / kSamples;
    result.max_displacement_mm =
        std::max(result.max_displacement_mm, (current.evaluate(t) - mm.evaluate(t)).norm());
  }
  return result;
}

}  // namespace ws
