#include "wiresculpt/curve/fit.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/vectors.h"

namespace ws {

void FitOptions::validate() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw OptionError(std::string("fit_closed_bspline: ") + what);
  };
  require(std::isfinite(mean_edge_length) && mean_edge_length >= 0.0,
          "mean_edge_length must be >= 0 (0: the path's mean segment length)");
  require(std::isfinite(curvature_threshold_factor) && curvature_threshold_factor > 0.0,
          "curvature_threshold_factor must be > 0");
  require(std::isfinite(spacing_factor) && spacing_factor > 0.0, "spacing_factor must be > 0");
  require(std::isfinite(curvature_window_factor) && curvature_window_factor > 0.0,
          "curvature_window_factor must be > 0");
  require(std::isfinite(smoothness) && smoothness >= 0.0, "smoothness must be >= 0");
  require(std::isfinite(tolerance_factor) && tolerance_factor > 0.0,
          "tolerance_factor must be > 0");
  require(parameter_corrections >= 0, "parameter_corrections must be >= 0");
  require(max_refinements >= 0, "max_refinements must be >= 0");
  require(std::isfinite(pin_tolerance_factor) && pin_tolerance_factor > 0.0,
          "pin_tolerance_factor must be > 0");
  require(std::isfinite(pin_weight) && pin_weight >= 1.0, "pin_weight must be >= 1");
}

namespace {

// The closed path after cleaning, with cumulative arc length s[j] (s[0] = 0, s[m] = L).
struct Path {
  Eigen::MatrixX3d x;
  std::vector<double> s;
  std::vector<int> of_input;  // per input point, its cleaned vertex (the one it repeats)
  int size() const { return static_cast<int>(x.rows()); }
  double length() const { return s.back(); }
  Vec3 point(int j) const { return x.row(((j % size()) + size()) % size()).transpose(); }
  // The point at arc length sigma (mod L) along the polyline.
  Vec3 at(double sigma) const {
    const double L = length();
    double r = std::fmod(sigma, L);
    if (r < 0.0) r += L;
    const auto it = std::upper_bound(s.begin(), s.end(), r);
    const int j = std::clamp(static_cast<int>(it - s.begin()) - 1, 0, size() - 1);
    const double seg = s[j + 1] - s[j];
    const double a = seg > 0.0 ? (r - s[j]) / seg : 0.0;
    return (1.0 - a) * point(j) + a * point(j + 1);
  }
};

Path clean_path(const Eigen::MatrixX3d& in) {
  if (!in.allFinite()) throw Error("fit_closed_bspline: the path has a non-finite coordinate");
  const double diag = in.rows() > 0 ? bounding_box(in).diagonal() : 0.0;
  const double eps = 1e-9 * diag;
  std::vector<int> keep;
  for (int j = 0; j < in.rows(); ++j) {
    if (keep.empty() || (in.row(j) - in.row(keep.back())).norm() > eps) keep.push_back(j);
  }
  while (keep.size() > 1 && (in.row(keep.back()) - in.row(keep.front())).norm() <= eps) {
    keep.pop_back();
  }
  if (keep.size() < 4) {
    throw Error("fit_closed_bspline: the path has " + std::to_string(keep.size()) +
                " distinct point(s) after removing repeats; a closed cubic B-spline needs at "
                "least 4");
  }
  Path p;
  p.of_input.assign(static_cast<std::size_t>(in.rows()), 0);
  for (std::size_t k = 0, j = 0; j < static_cast<std::size_t>(in.rows()); ++j) {
    while (k + 1 < keep.size() && static_cast<int>(j) >= keep[k + 1]) ++k;
    p.of_input[j] = static_cast<int>(k);
  }
  p.x.resize(static_cast<int>(keep.size()), 3);
  for (int j = 0; j < p.x.rows(); ++j) p.x.row(j) = in.row(keep[j]);
  p.s.assign(keep.size() + 1, 0.0);
  for (int j = 0; j < p.size(); ++j) p.s[j + 1] = p.s[j] + (p.point(j + 1) - p.point(j)).norm();
  return p;
}

// Menger curvature (inverse circumradius) of the triangle a, b, c; 0 when degenerate.
double menger_curvature(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double ab = (b - a).norm(), bc = (c - b).norm(), ca = (a - c).norm();
  const double denom = ab * bc * ca;
  if (denom <= 0.0) return 0.0;
  return 2.0 * (b - a).cross(c - a).norm() / denom;
}

// Knot positions (arc lengths along the path, sorted, starting with 0) of step 2 of the header.
std::vector<double> initial_knots(const Path& p, double lbar, const FitOptions& o) {
  const int m = p.size();
  const double L = p.length();
  const double w = std::min(o.curvature_window_factor * lbar, 0.25 * L);
  std::vector<double> kappa(m);
  for (int j = 0; j < m; ++j) {
    kappa[j] = menger_curvature(p.at(p.s[j] - w), p.point(j), p.at(p.s[j] + w));
  }
  const double threshold = o.curvature_threshold_factor / lbar;

  // Curvature knots: strongest first, each at least l̄ (along the path) from those kept.
  std::vector<int> order;
  for (int j = 1; j < m; ++j) {
    if (kappa[j] > threshold) order.push_back(j);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return kappa[a] > kappa[b]; });
  std::vector<double> fixed = {0.0};
  for (int j : order) {
    bool far = true;
    for (double k : fixed) {
      const double d = std::abs(p.s[j] - k);
      far = far && std::min(d, L - d) >= lbar;
    }
    if (far) fixed.push_back(p.s[j]);
  }
  std::sort(fixed.begin(), fixed.end());

  // Fill every gap longer than the spacing (and than L / 4, so there are >= 4 spans) with
  // equal pieces: equal span lengths keep a uniform-knot spline's speed even, where knots
  // snapped to unevenly spaced vertices make its curvature ripple.
  const double max_gap = std::min(o.spacing_factor * lbar, 0.25 * L);
  std::vector<double> knots;
  for (size_t k = 0; k < fixed.size(); ++k) {
    const double a = fixed[k], b = k + 1 < fixed.size() ? fixed[k + 1] : L;
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a) / max_gap - 1e-9)));
    for (int q = 0; q < pieces; ++q) knots.push_back(a + (b - a) * q / pieces);
  }
  return knots;
}

// The data the least squares fits: the path vertices and points on its segments so that
// consecutive data points are at most l̄ / 4 apart (every span, at least l̄ / 2 long, then
// holds data), with their arc lengths and, per path vertex, its data index.
struct Data {
  Eigen::MatrixX3d x;
  std::vector<double> s;  // arc length of each data point; s.back() = L closes the loop
  std::vector<int> of_vertex;
  std::vector<double> weight;  // per data point: 1, or the pin weight at a pinned vertex
  int size() const { return static_cast<int>(x.rows()); }
  Vec3 point(int d) const { return x.row(((d % size()) + size()) % size()).transpose(); }
};

Data densify(const Path& p, double lbar) {
  const int m = p.size();
  const double step = 0.25 * lbar;
  std::vector<Vec3> pts;
  Data out;
  for (int j = 0; j < m; ++j) {
    out.of_vertex.push_back(static_cast<int>(pts.size()));
    const double seg = p.s[j + 1] - p.s[j];
    const int pieces = std::max(1, static_cast<int>(std::ceil(seg / step - 1e-9)));
    for (int q = 0; q < pieces; ++q) {
      const double a = static_cast<double>(q) / pieces;
      pts.push_back((1.0 - a) * p.point(j) + a * p.point(j + 1));
      out.s.push_back(p.s[j] + a * seg);
    }
  }
  out.s.push_back(p.length());
  out.weight.assign(pts.size(), 1.0);
  out.x.resize(static_cast<int>(pts.size()), 3);
  for (size_t d = 0; d < pts.size(); ++d) out.x.row(static_cast<int>(d)) = pts[d].transpose();
  return out;
}

// Data parameters from the knots: knot k at t = k, arc length linearly in between.
Eigen::VectorXd chord_parameters(const Data& data, const std::vector<double>& knots) {
  const int nd = data.size(), n = static_cast<int>(knots.size());
  const double L = data.s.back();
  Eigen::VectorXd t(nd);
  int k = 0;
  for (int d = 0; d < nd; ++d) {
    while (k + 1 < n && knots[k + 1] <= data.s[d]) ++k;
    const double a = knots[k], b = k + 1 < n ? knots[k + 1] : L;
    t[d] = k + (data.s[d] - a) / (b - a);
  }
  return t;
}

struct Solver {
  const Data& data;
  double lbar;
  double smoothness;

  // Penalised least squares of the header's step 4 for fixed data parameters t.
  Eigen::MatrixX3d solve(const Eigen::VectorXd& t, const std::vector<double>& knots,
                         const std::vector<double>& span_weight) const {
    const int nd = data.size(), n = static_cast<int>(knots.size());
    const double L = data.s.back();
    // The normal matrix is cyclically banded (a control point meets the 3 on either side):
    // accumulate its 7 diagonals densely, band[i][3 + o] = N(i, i + o mod n).
    std::vector<std::array<double, 7>> band(n, std::array<double, 7>{});
    auto add = [&](int i, int o, double v) { band[(i % n + n) % n][3 + o] += v; };
    Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(n, 3);
    for (int d = 0; d < nd; ++d) {
      const double ds = 0.5 * (data.s[d + 1] - (d > 0 ? data.s[d - 1] : data.s[nd - 1] - L));
      const double w = data.weight[d] * ds / L;
      double r = std::fmod(t[d], static_cast<double>(n));
      if (r < 0.0) r += n;
      const int i = std::min(static_cast<int>(std::floor(r)), n - 1);
      const double u = r - i, v = 1.0 - u;
      const double b[4] = {v * v * v / 6.0, (3.0 * u * u * u - 6.0 * u * u + 4.0) / 6.0,
                           (-3.0 * u * u * u + 3.0 * u * u + 3.0 * u + 1.0) / 6.0, u * u * u / 6.0};
      for (int a = 0; a < 4; ++a) {
        const int ia = (i + a) % n;
        rhs.row(ia) += w * b[a] * data.x.row(d);
        for (int c = 0; c < 4; ++c) add(i + a, c - a, w * b[a] * b[c]);
      }
    }
    // ∫₀¹ |C''|² du = (|Da|² + Da·Db + |Db|²) / 3 with Da, Db the span's two second differences.
    const double A[4] = {1.0, -2.0, 1.0, 0.0}, B[4] = {0.0, 1.0, -2.0, 1.0};
    for (int i = 0; i < n; ++i) {
      const double h = (i + 1 < n ? knots[i + 1] : L) - knots[i];
      const double w = smoothness * span_weight[i] * std::pow(lbar, 4) / (h * h * h * L);
      if (w == 0.0) continue;
      for (int a = 0; a < 4; ++a) {
        for (int c = 0; c < 4; ++c) {
          const double q = (A[a] * A[c] + 0.5 * (A[a] * B[c] + B[a] * A[c]) + B[a] * B[c]) / 3.0;
          if (q != 0.0) add(i + a, c - a, w * q);
        }
      }
    }
    // For n < 7 several offsets land on the same entry; the triplets sum them.
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(static_cast<size_t>(7) * n);
    for (int i = 0; i < n; ++i) {
      for (int o = -3; o <= 3; ++o) {
        if (band[i][3 + o] != 0.0) entries.emplace_back(i, ((i + o) % n + n) % n, band[i][3 + o]);
      }
    }
    Eigen::SparseMatrix<double> N(n, n);
    N.setFromTriplets(entries.begin(), entries.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(N);
    if (ldlt.info() != Eigen::Success) {
      throw SolverError("fit_closed_bspline: the least-squares system could not be factored (" +
                        std::to_string(n) + " control points, " + std::to_string(nd) +
                        " data points)");
    }
    Eigen::MatrixX3d P = ldlt.solve(rhs);
    if (!P.allFinite()) throw SolverError("fit_closed_bspline: the least-squares solve gave NaN");
    return P;
  }
};

// Closest parameter of x within ±window of t, returned as the representative nearest t.
double local_closest(const ClosedBSpline& s, const Vec3& x, double t, double window) {
  const double n = s.period();
  double c = s.closest_parameter(x, t - window, t + window);
  c += n * std::round((t - c) / n);
  return c;
}

// Hoschek's correction step: Newton on (C(t) - x)·C'(t) from the current parameter, which is
// already near its foot point; the windowed search when Newton does not end at a closer local
// minimum.
double corrected_parameter(const ClosedBSpline& s, const Vec3& x, double t) {
  double c = t;
  bool ok = false;
  for (int it = 0; it < 8; ++it) {
    const Vec3 d = s.evaluate(c) - x, d1 = s.derivative(c, 1), d2 = s.derivative(c, 2);
    const double f = d.dot(d1), fp = d1.squaredNorm() + d.dot(d2);
    if (!(fp > 0.0)) break;
    const double step = std::clamp(-f / fp, -0.25, 0.25);
    c += step;
    if (std::abs(step) < 1e-12) {
      ok = true;
      break;
    }
  }
  if (ok && std::abs(c - t) <= 1.0 &&
      (s.evaluate(c) - x).squaredNorm() <= (s.evaluate(t) - x).squaredNorm()) {
    return c;
  }
  return local_closest(s, x, t, 1.0);
}

struct Deviation {
  std::vector<double> vertex;      // per path vertex, to the curve
  std::vector<double> span_curve;  // per span, max distance of its curve samples to the path
  double max_vertex = 0.0, mean_vertex = 0.0, max_curve = 0.0;
};

constexpr double kWindow = 1.5;  // spans searched around a parameter (header, step 5)

// t: data parameters, non-decreasing from t[0] in [0, n) over one period.
Deviation measure(const ClosedBSpline& s, const Path& p, const Data& data,
                  const Eigen::VectorXd& t) {
  const int m = p.size(), nd = data.size(), n = s.num_spans();
  Deviation d;
  d.vertex.resize(m);
  for (int j = 0; j < m; ++j) {
    const double c = local_closest(s, p.point(j), t[data.of_vertex[j]], kWindow);
    d.vertex[j] = (s.evaluate(c) - p.point(j)).norm();
    d.max_vertex = std::max(d.max_vertex, d.vertex[j]);
    d.mean_vertex += d.vertex[j] / m;
  }
  // Curve samples back to the path: the data polyline is the path, and its segments with
  // parameters within the window are found by binary search on the parameters extended over
  // three periods.
  std::vector<double> ext(static_cast<size_t>(3 * nd + 1));
  for (int r = 0; r < 3; ++r) {
    for (int e = 0; e < nd; ++e) ext[r * nd + e] = t[e] + (r - 1) * n;
  }
  ext[3 * nd] = t[0] + 2.0 * n;
  constexpr int kPerSpan = 8;
  d.span_curve.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < kPerSpan; ++k) {
      double tc = i + (k + 0.5) / kPerSpan;
      if (tc < t[0]) tc += n;
      const Vec3 q = s.evaluate(tc);
      const auto lo_it = std::lower_bound(ext.begin(), ext.end(), tc - kWindow);
      const auto hi_it = std::upper_bound(ext.begin(), ext.end(), tc + kWindow);
      const int lo = std::max(0, static_cast<int>(lo_it - ext.begin()) - 1);
      const int hi = std::min(3 * nd, static_cast<int>(hi_it - ext.begin()));
      double best = std::numeric_limits<double>::infinity();
      for (int e = lo; e < hi; ++e) {
        best = std::min(best, point_segment_distance(q, data.point(e), data.point(e + 1)));
      }
      if (!std::isfinite(best)) best = 0.0;
      d.span_curve[i] = std::max(d.span_curve[i], best);
    }
    d.max_curve = std::max(d.max_curve, d.span_curve[i]);
  }
  return d;
}

// Solves for the control points at parameters t, then applies `parameter_corrections` rounds of
// Hoschek's correction (each parameter moved to its closest curve point, order kept), solving
// again after each; t is left as the last solve's. Counts the solves in `iterations`.
ClosedBSpline solve_with_corrections(const Solver& solver, const Data& data,
                                     const std::vector<double>& knots,
                                     const std::vector<double>& span_weight,
                                     const FitOptions& options, Eigen::VectorXd& t,
                                     int& iterations) {
  const int n = static_cast<int>(knots.size());
  const int nd = data.size();
  ClosedBSpline spline = make_closed_bspline(solver.solve(t, knots, span_weight));
  ++iterations;
  for (int c = 0; c < options.parameter_corrections; ++c) {
    Eigen::VectorXd corrected(nd);
    for (int e = 0; e < nd; ++e) corrected[e] = corrected_parameter(spline, data.point(e), t[e]);
    for (int e = 1; e < nd; ++e) corrected[e] = std::max(corrected[e], corrected[e - 1]);
    for (int e = nd - 1; e >= 0 && corrected[e] >= corrected[0] + n; --e) {
      corrected[e] = std::nextafter(corrected[0] + n, corrected[0]);
    }
    t = corrected;
    spline = make_closed_bspline(solver.solve(t, knots, span_weight));
    ++iterations;
  }
  return spline;
}

// Spans out of tolerance get a knot at their worst path vertex (or their middle) and half their
// bending weight, and so do their neighbours' weights (a span's bend is shaped by its neighbours'
// control points too). Spans shorter than l̄ are not split (no span below l̄ / 2). Returns false
// when no span is out of tolerance.
bool refine_knots(const Path& p, const Deviation& dev, const Eigen::VectorXd& t, const Data& data,
                  const std::vector<double>& vertex_tol, double tol, double lbar,
                  std::vector<double>& knots, std::vector<double>& span_weight) {
  const int n = static_cast<int>(knots.size());
  const int m = p.size();
  const double L = p.length();
  std::vector<double> span_vertex_max(n, 0.0);
  std::vector<int> span_worst(n, -1);
  for (int j = 0; j < m; ++j) {
    double r = std::fmod(t[data.of_vertex[j]], static_cast<double>(n));
    if (r < 0.0) r += n;
    const int i = std::min(static_cast<int>(r), n - 1);
    const double scaled = dev.vertex[j] * tol / vertex_tol[j];  // pins count relative to theirs
    if (scaled > span_vertex_max[i]) {
      span_vertex_max[i] = scaled;
      span_worst[i] = j;
    }
  }
  std::vector<char> bad(n, 0), relax(n, 0);
  for (int i = 0; i < n; ++i) {
    bad[i] = std::max(span_vertex_max[i], dev.span_curve[i]) > tol;
    if (bad[i]) {
      for (int k = -2; k <= 2; ++k) relax[((i + k) % n + n) % n] = 1;
    }
  }
  std::vector<double> new_knots, new_weight;
  bool changed = false;
  for (int i = 0; i < n; ++i) {
    const double a = knots[i], b = i + 1 < n ? knots[i + 1] : L;
    new_knots.push_back(a);
    const double w = relax[i] ? 0.5 * span_weight[i] : span_weight[i];
    new_weight.push_back(w);
    if (!bad[i]) continue;
    changed = true;
    if (b - a < lbar) continue;
    double at = 0.5 * (a + b);
    if (span_vertex_max[i] > tol) {
      const double sv = p.s[span_worst[i]];
      if (sv >= a + 0.25 * lbar && sv <= b - 0.25 * lbar) at = sv;
    }
    new_knots.push_back(at);
    new_weight.push_back(w);
  }
  if (!changed) return false;
  knots = std::move(new_knots);
  span_weight = std::move(new_weight);
  return true;
}

}  // namespace

FitResult fit_closed_bspline(const Eigen::MatrixX3d& closed_path, const FitOptions& options) {
  options.validate();
  const Path p = clean_path(closed_path);
  const int m = p.size();
  const double L = p.length();
  const double lbar = options.mean_edge_length > 0.0 ? options.mean_edge_length : L / m;
  const double tol = options.tolerance_factor * lbar;
  Data data = densify(p, lbar);
  // Pinned vertices: their own tolerance and a heavier data weight.
  const double pin_tol = options.pin_tolerance_factor * lbar;
  std::vector<double> vertex_tol(m, tol);
  for (int pin : options.pins) {
    if (pin < 0 || pin >= closed_path.rows())
      throw OptionError("fit_closed_bspline: pin " + std::to_string(pin) + " is not a path index");
    const int j = p.of_input[pin];
    vertex_tol[j] = std::min(vertex_tol[j], pin_tol);
    data.weight[data.of_vertex[j]] = options.pin_weight;
  }
  const Solver solver{data, lbar, options.smoothness};

  std::vector<double> knots = initial_knots(p, lbar, options);
  std::vector<double> span_weight(knots.size(), 1.0);

  FitResult best;
  double best_error = std::numeric_limits<double>::infinity();
  int iterations = 0;
  for (int round = 0; round <= options.max_refinements; ++round) {
    const int n = static_cast<int>(knots.size());
    Eigen::VectorXd t = chord_parameters(data, knots);
    const ClosedBSpline spline =
        solve_with_corrections(solver, data, knots, span_weight, options, t, iterations);
    // Shift parameters to start at t[0] in [0, n) so the deviation search sees them in order.
    t.array() -= n * std::floor(t[0] / n);
    const Deviation dev = measure(spline, p, data, t);
    // The error in units of each vertex's own tolerance (pins have a tighter one).
    double pin_dev = 0.0, excess = dev.max_curve / tol;
    for (int j = 0; j < m; ++j) {
      excess = std::max(excess, dev.vertex[j] / vertex_tol[j]);
      if (vertex_tol[j] < tol) pin_dev = std::max(pin_dev, dev.vertex[j]);
    }
    const double error = excess * tol;
    if (error < best_error) {
      best_error = error;
      best.spline = spline;
      best.max_deviation = dev.max_vertex;
      best.mean_deviation = dev.mean_vertex;
      best.max_curve_to_path = dev.max_curve;
      best.within_tolerance = error <= tol;
      best.max_pin_deviation = pin_dev;
      best.refinements = round;
      best.path_parameters.resize(m);
      for (int j = 0; j < m; ++j) best.path_parameters[j] = t[data.of_vertex[j]];
      best.knot_arc_lengths = knots;
    }
    if (error <= tol || round == options.max_refinements) break;
    if (!refine_knots(p, dev, t, data, vertex_tol, tol, lbar, knots, span_weight)) break;
  }
  best.tolerance = tol;
  best.iterations = iterations;
  best.mean_edge_length = lbar;
  best.path = p.x;
  return best;
}

}  // namespace ws
