#include "wiresculpt/fabricate/bends.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/vectors.h"

namespace ws {

void BendOptions::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw OptionError("bends: " + what);
  };
  require(std::isfinite(tolerance_mm) && tolerance_mm > 0.0,
          "tolerance_mm must be positive, got " + std::to_string(tolerance_mm));
  require(std::isfinite(max_bend_deg) && max_bend_deg >= 0.0 && max_bend_deg < 180.0,
          "max_bend_deg must be in [0, 180) (0: no limit), got " + std::to_string(max_bend_deg));
  require(max_vertices >= 4, "max_vertices must be >= 4, got " + std::to_string(max_vertices));
}

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr int kDeviationSamples = 16;  // per piece, plus kSamplesPerSpan per span it covers
constexpr int kSamplesPerSpan = 8;
constexpr int kSegmentSamples = 16;  // points per segment for its distance to the curve

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// v (⊥ d) turned about the unit axis d by phi radians, right-hand rule.
Vec3 rotate_about(const Vec3& v, const Vec3& d, double phi) {
  return std::cos(phi) * v + std::sin(phi) * d.cross(v);
}

// The two-sided distance between a curve piece (the polyline of its samples c) and its segment
// a b: the largest distance from a curve sample to the segment, and from a point of the segment
// (its ends, the polygon's vertices, included) to the piece.
double piece_deviation(const std::vector<Vec3>& c, const Vec3& a, const Vec3& b) {
  double dev = 0.0;
  for (const Vec3& q : c) dev = std::max(dev, point_segment_distance(q, a, b));
  for (int i = 0; i <= kSegmentSamples; ++i) {
    const Vec3 q = a + (b - a) * (static_cast<double>(i) / kSegmentSamples);
    double nearest = INFINITY;
    for (size_t j = 0; j + 1 < c.size(); ++j)
      nearest = std::min(nearest, point_segment_distance(q, c[j], c[j + 1]));
    dev = std::max(dev, nearest);
  }
  return dev;
}

struct Polygon {
  Eigen::MatrixX3d V;
  std::vector<double> deviation;  // per edge k (V_k → V_{k+1})
  std::vector<double> turn;       // per vertex, radians (turn[0] is the closing angle)
};

Polygon build_polygon(const ClosedBSpline& s, const std::vector<double>& t) {
  const int m = static_cast<int>(t.size());
  const double n = s.period();
  auto t_at = [&](int k) { return k >= m ? t[k - m] + n : t[k]; };
  std::vector<Vec3> on_curve(static_cast<size_t>(m));
  for (int k = 0; k < m; ++k) on_curve[k] = s.evaluate(t[k]);
  Polygon p;
  p.V.resize(m, 3);
  for (int k = 0; k < m; ++k) {
    const Vec3 d1 = s.derivative(t[k], 1), d2 = s.derivative(t[k], 2);
    const double speed2 = d1.squaredNorm();
    Vec3 offset = Vec3::Zero();
    if (speed2 > 0.0) {
      const Vec3 inward = d2 - (d2.dot(d1) / speed2) * d1;  // towards the centre of curvature
      const double kappa = s.curvature(t[k]);
      const double c_prev = (on_curve[k] - on_curve[(k + m - 1) % m]).squaredNorm();
      const double c_next = (on_curve[(k + 1) % m] - on_curve[k]).squaredNorm();
      const double delta = kappa * 0.5 * (c_prev + c_next) / 24.0;
      if (inward.norm() > 0.0 && std::isfinite(delta)) offset = -delta * inward.normalized();
    }
    p.V.row(k) = (on_curve[k] + offset).transpose();
  }
  p.deviation.resize(static_cast<size_t>(m));
  std::vector<Vec3> c;
  for (int k = 0; k < m; ++k) {
    const Vec3 a = p.V.row(k).transpose(), b = p.V.row((k + 1) % m).transpose();
    const double t0 = t_at(k), t1 = t_at(k + 1);
    const int samples =
        kDeviationSamples + static_cast<int>(std::ceil(kSamplesPerSpan * (t1 - t0)));
    c.resize(static_cast<size_t>(samples) + 1);
    for (int j = 0; j <= samples; ++j) c[j] = s.evaluate(t0 + (t1 - t0) * j / samples);
    p.deviation[k] = piece_deviation(c, a, b);
  }
  p.turn.resize(static_cast<size_t>(m));
  for (int k = 0; k < m; ++k) {
    const Vec3 in = p.V.row(k) - p.V.row((k + m - 1) % m);
    const Vec3 out = p.V.row((k + 1) % m) - p.V.row(k);
    p.turn[k] = angle_between(in, out);
  }
  return p;
}

}  // namespace

namespace {

// The feed polygon's parameters: from 8 vertices evenly spaced in parameter (each piece well short
// of a half turn for any curve the knots can resolve), pieces whose deviation (both ways,
// corners included) is over the tolerance, or whose turn is over max_bend, are halved until none
// is (or max_vertices is reached). Deviation sampling is dense per span, so no wiggle inside a
// long piece is missed. Returns the polygon of the parameters in `t`.
Polygon refine_polygon(const ClosedBSpline& mm, const BendOptions& options,
                       std::vector<double>& t) {
  const double n = mm.period();
  const double tol = options.tolerance_mm;
  const double max_bend = options.max_bend_deg / kDeg;
  t.clear();
  for (int k = 0; k < 8; ++k) t.push_back(n * k / 8.0);
  Polygon poly;
  for (;;) {
    poly = build_polygon(mm, t);
    const int m = static_cast<int>(t.size());
    std::vector<char> split(static_cast<size_t>(m), 0);
    for (int k = 0; k < m; ++k) {
      if (poly.deviation[k] > tol) split[k] = 1;
      // Turns at V_1 .. V_{m−1} are bends; V_0 is where the ends are joined.
      if (max_bend > 0.0 && k > 0 && poly.turn[k] > max_bend) split[k] = split[k - 1] = 1;
    }
    // Pieces too short in parameter to split further are left alone.
    std::vector<std::pair<double, int>> wanted;  // (badness, edge)
    for (int k = 0; k < m; ++k) {
      if (!split[k]) continue;
      const double t1 = k + 1 < m ? t[k + 1] : n;
      if (t1 - t[k] < 1e-9) continue;
      wanted.emplace_back(-poly.deviation[k] / tol, k);
    }
    if (wanted.empty() || m >= options.max_vertices) break;
    const size_t room = static_cast<size_t>(options.max_vertices - m);
    if (wanted.size() > room) {
      std::stable_sort(wanted.begin(), wanted.end());
      wanted.resize(room);
    }
    std::vector<char> chosen(static_cast<size_t>(m), 0);
    for (const auto& w : wanted) chosen[w.second] = 1;
    std::vector<double> next;
    next.reserve(t.size() + wanted.size());
    for (int k = 0; k < m; ++k) {
      next.push_back(t[k]);
      if (chosen[k]) next.push_back(0.5 * (t[k] + (k + 1 < m ? t[k + 1] : n)));
    }
    t = std::move(next);
  }

  return poly;
}

// The steps from the polygon's own directions: the feed direction d is the polygon's edge, and
// the reference normal n is carried by the bend convention but made perpendicular to d again
// after every step, so rounding cannot grow along the steps and bend_deg is the polygon's real
// turn. Fills start_*, steps, max_bend_achieved_deg, final_feed_mm and total_feed_mm.
void plan_steps(const ClosedBSpline& mm, const std::vector<double>& t, BendPlan& plan) {
  const int m = static_cast<int>(t.size());
  const Eigen::MatrixX3d& V = plan.vertices;
  std::vector<Vec3> dir(static_cast<size_t>(m));
  std::vector<double> feed(static_cast<size_t>(m));
  for (int k = 0; k < m; ++k) {
    const Vec3 e = V.row((k + 1) % m) - V.row(k);
    feed[k] = e.norm();
    dir[k] = e / feed[k];
  }
  plan.start_mm = V.row(0).transpose();
  plan.start_direction = dir[0];
  {
    const Vec3 b = dir[1] - dir[1].dot(dir[0]) * dir[0];
    plan.start_normal = b.norm() > 1e-12 ? Vec3(b.normalized()) : any_perpendicular(dir[0]);
  }

  Vec3 nrm = plan.start_normal;
  double arc = 0.0;
  for (int k = 1; k < m; ++k) {
    arc += mm.length(t[k - 1], t[k]);
    const Vec3 d = dir[k - 1], target = dir[k];
    nrm = (nrm - nrm.dot(d) * d).normalized();
    const double theta = angle_between(d, target);
    Vec3 b = target - target.dot(d) * d;
    double phi = 0.0;
    // Step 1 bends towards start_normal by definition: no turn.
    if (k > 1 && b.norm() > 1e-12) {
      b.normalize();
      phi = std::atan2(d.dot(nrm.cross(b)), nrm.dot(b));
      if (phi <= -std::numbers::pi) phi = std::numbers::pi;  // the range is (−180, 180]
    }
    BendStep step;
    step.step = k;
    step.arc_mm = arc;
    step.feed_mm = feed[k - 1];
    step.rotate_deg = std::min(phi * kDeg, 180.0);  // π·(180/π) may round above 180
    step.bend_deg = theta * kDeg;
    plan.steps.push_back(step);
    plan.max_bend_achieved_deg = std::max(plan.max_bend_achieved_deg, step.bend_deg);
    // The normal after the bend, as the replay carries it.
    const Vec3 nr = rotate_about(nrm, d, phi);
    nrm = -std::sin(theta) * d + std::cos(theta) * nr;
  }
  plan.final_feed_mm = feed[m - 1];
  plan.closing_angle_deg = angle_between(dir[m - 1], dir[0]) * kDeg;
  plan.total_feed_mm = 0.0;
  for (double f : feed) plan.total_feed_mm += f;
}

}  // namespace

BendPlan plan_bends(const ClosedBSpline& mm, const BendOptions& options) {
  options.validate();
  mm.validate();
  std::vector<double> t;
  const Polygon poly = refine_polygon(mm, options, t);
  const int m = static_cast<int>(t.size());
  BendPlan plan;
  plan.tolerance_mm = options.tolerance_mm;
  plan.vertices = poly.V;
  plan.parameters = Eigen::Map<const Eigen::VectorXd>(t.data(), m);
  plan.curve_length_mm = mm.length();
  plan.max_deviation_mm = *std::max_element(poly.deviation.begin(), poly.deviation.end());
  plan_steps(mm, t, plan);
  plan.within_tolerance =
      plan.max_deviation_mm <= options.tolerance_mm &&
      (options.max_bend_deg == 0.0 || plan.max_bend_achieved_deg <= options.max_bend_deg + 1e-9);
  return plan;
}

Eigen::MatrixX3d replay_bends(const BendPlan& plan) {
  const int steps = static_cast<int>(plan.steps.size());
  Eigen::MatrixX3d out(steps + 2, 3);
  Vec3 p = plan.start_mm, d = plan.start_direction.normalized();
  Vec3 nrm = plan.start_normal - plan.start_normal.dot(d) * d;
  nrm.normalize();
  out.row(0) = p.transpose();
  for (int k = 0; k < steps; ++k) {
    const BendStep& s = plan.steps[k];
    p += s.feed_mm * d;
    out.row(k + 1) = p.transpose();
    const double phi = s.rotate_deg / kDeg, theta = s.bend_deg / kDeg;
    const Vec3 nr = rotate_about(nrm, d, phi);
    const Vec3 d_new = std::cos(theta) * d + std::sin(theta) * nr;
    nrm = -std::sin(theta) * d + std::cos(theta) * nr;
    d = d_new.normalized();  // kept orthonormal, so that rounding does not grow
    nrm = (nrm - nrm.dot(d) * d).normalized();
  }
  p += plan.final_feed_mm * d;
  out.row(steps + 1) = p.transpose();
  return out;
}

}  // namespace ws

namespace ws {

namespace {

double round_to(double v, double step) { return std::round(v / step) * step + 0.0; }

}  // namespace

RoundedBends round_bends(const BendPlan& plan, double feed_step_mm, double angle_step_deg) {
  if (!(feed_step_mm > 0.0 && angle_step_deg > 0.0))
    throw OptionError("bends: rounding steps must be positive");
  const Eigen::Index m = plan.vertices.rows();
  auto vertex = [&](Eigen::Index k) -> Vec3 { return plan.vertices.row(k % m).transpose(); };
  RoundedBends out;
  Vec3 p = plan.start_mm, d = plan.start_direction.normalized();
  Vec3 nrm = (plan.start_normal - plan.start_normal.dot(d) * d).normalized();
  for (const BendStep& exact : plan.steps) {
    const Eigen::Index k = exact.step;
    BendStep s = exact;
    // Feed to the point of the line nearest the polygon's vertex k.
    s.feed_mm = round_to(std::max(0.0, (vertex(k) - p).dot(d)), feed_step_mm);
    p += s.feed_mm * d;
    // Turn and bend towards the polygon's next vertex, from where the wire really is.
    const Vec3 target = (vertex(k + 1) - p).normalized();
    const double theta = angle_between(d, target);
    Vec3 b = target - target.dot(d) * d;
    double phi = 0.0;
    if (b.norm() > 1e-12) {
      b.normalize();
      phi = std::atan2(d.dot(nrm.cross(b)), nrm.dot(b));
    }
    s.bend_deg = std::min(round_to(theta * kDeg, angle_step_deg), 180.0 - angle_step_deg);
    s.rotate_deg = round_to(phi * kDeg, angle_step_deg);
    if (s.rotate_deg <= -180.0) s.rotate_deg += 360.0;  // the range is (−180, 180]
    if (s.rotate_deg > 180.0) s.rotate_deg -= 360.0;
    const double ph = s.rotate_deg / kDeg, th = s.bend_deg / kDeg;
    const Vec3 nr = rotate_about(nrm, d, ph);
    const Vec3 d_new = std::cos(th) * d + std::sin(th) * nr;
    nrm = -std::sin(th) * d + std::cos(th) * nr;
    d = d_new.normalized();
    nrm = (nrm - nrm.dot(d) * d).normalized();
    out.steps.push_back(s);
  }
  out.final_feed_mm = round_to(std::max(0.0, (plan.start_mm - p).dot(d)), feed_step_mm);
  return out;
}

}  // namespace ws
