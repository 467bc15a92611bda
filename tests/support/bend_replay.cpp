#include "support/bend_replay.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>

namespace ws::test {

std::vector<BendRow> parse_bends_csv(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "step,arc_mm,feed_mm,rotate_deg,bend_deg");
  std::vector<BendRow> rows;
  while (std::getline(in, line)) {
    BendRow r;
    char c1 = 0, c2 = 0, c3 = 0, c4 = 0;
    std::istringstream s(line);
    s >> r.step >> c1 >> r.arc >> c2 >> r.feed >> c3 >> r.rotate >> c4 >> r.bend;
    EXPECT_FALSE(s.fail()) << line;
    EXPECT_TRUE(c1 == ',' && c2 == ',' && c3 == ',' && c4 == ',') << line;
    EXPECT_EQ(r.step, static_cast<int>(rows.size()) + 1) << line;
    rows.push_back(r);
  }
  return rows;
}

std::vector<BendRow> parse_steps_md(const std::string& text) {
  static const std::regex bend_row(
      R"(^\| (\d+) \| (-?[\d.]+) \| feed (-?[\d.]+) mm \| turn the wire (-?[\d.]+)° \| bend (-?[\d.]+)° \|$)");
  static const std::regex last_row(R"(^\| (\d+) \| (-?[\d.]+) \| feed (-?[\d.]+) mm \| — \|)");
  std::istringstream in(text);
  std::string line;
  std::vector<BendRow> rows;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, bend_row)) {
      rows.push_back(
          {std::stoi(m[1]), std::stod(m[2]), std::stod(m[3]), std::stod(m[4]), std::stod(m[5])});
    } else if (std::regex_search(line, m, last_row)) {
      rows.push_back({std::stoi(m[1]), std::stod(m[2]), std::stod(m[3]), 0.0, 0.0});
    } else {
      continue;
    }
    EXPECT_EQ(rows.back().step, static_cast<int>(rows.size())) << line;
  }
  return rows;
}

namespace {

// Rodrigues' formula for any v (not only v ⊥ axis), axis unit.
Vec3 turned(const Vec3& v, const Vec3& axis, double rad) {
  return v * std::cos(rad) + axis.cross(v) * std::sin(rad) +
         axis * axis.dot(v) * (1.0 - std::cos(rad));
}

double to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double u = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - a - u * ab).norm();
}

}  // namespace

std::vector<Vec3> replay_rows(const std::vector<BendRow>& rows, Vec3 p, Vec3 d, Vec3 n) {
  d.normalize();
  n = (n - n.dot(d) * d).normalized();
  std::vector<Vec3> pts{p};
  for (const BendRow& r : rows) {
    p += r.feed * d;
    pts.push_back(p);
    n = turned(n, d, r.rotate * std::numbers::pi / 180.0);
    const double t = r.bend * std::numbers::pi / 180.0;
    const Vec3 d2 = std::cos(t) * d + std::sin(t) * n;
    n = -std::sin(t) * d + std::cos(t) * n;
    d = d2;
  }
  return pts;
}

Eigen::MatrixX3d read_obj_polyline(const std::filesystem::path& obj) {
  std::ifstream in(obj);
  std::string line;
  std::vector<Vec3> v;
  std::vector<int> l;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      Vec3 p;
      s >> p.x() >> p.y() >> p.z();
      v.push_back(p);
    } else if (tag == "l") {  // segments chained: a shared end point is listed once
      int i;
      bool first = true;
      while (s >> i) {
        if (!(first && !l.empty() && l.back() == i - 1)) l.push_back(i - 1);
        first = false;
      }
    }
  }
  Eigen::MatrixX3d out(static_cast<Eigen::Index>(l.size()), 3);
  for (std::size_t k = 0; k < l.size(); ++k)
    out.row(static_cast<Eigen::Index>(k)) = v.at(l[k]).transpose();
  return out;
}

ReplayDistance replay_distance(const std::vector<Vec3>& strand, const Eigen::MatrixX3d& curve,
                               int per_segment) {
  ReplayDistance r;
  const Eigen::Index n = curve.rows();
  auto to_curve = [&](const Vec3& p) {
    double best = INFINITY;
    for (Eigen::Index i = 0; i < n; ++i)
      best = std::min(best,
                      to_segment(p, curve.row(i).transpose(), curve.row((i + 1) % n).transpose()));
    return best;
  };
  for (std::size_t k = 0; k + 1 < strand.size(); ++k)
    for (int j = 0; j <= per_segment; ++j) {
      const Vec3 p = strand[k] + (strand[k + 1] - strand[k]) * (double(j) / per_segment);
      const double dist = to_curve(p);
      if (dist > r.strand_to_curve) r.strand_to_curve = dist, r.worst_step = static_cast<int>(k);
    }
  for (Eigen::Index i = 0; i < n; ++i) {
    double best = INFINITY;
    for (std::size_t k = 0; k + 1 < strand.size(); ++k)
      best = std::min(best, to_segment(curve.row(i).transpose(), strand[k], strand[k + 1]));
    r.curve_to_strand = std::max(r.curve_to_strand, best);
  }
  return r;
}

}  // namespace ws::test
