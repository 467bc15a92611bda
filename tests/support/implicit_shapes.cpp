#include "support/implicit_shapes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "wiresculpt/mesh/repair.h"
#include "wiresculpt/mesh/working_mesh.h"

namespace ws::test {
namespace {

// Distance estimate to a round cone: the distance to the nearest point of the axis segment minus
// the radius interpolated there (exact for equal radii, a close bound otherwise).
double round_cone_value(const RoundCone& c, const Vec3& p) {
  const Vec3 ab = c.b - c.a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - c.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (c.a + t * ab)).norm() - (c.ra + t * (c.rb - c.ra));
}

// Polynomial smooth minimum of width k (Quilez): equals min(a, b) when |a - b| >= k.
double smooth_min(double a, double b, double k) {
  if (k <= 0.0) return std::min(a, b);
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - 0.25 * h * h * k;
}

// The six tetrahedra of a cube around its diagonal from corner 0 to corner 7 (corner bits x, y,
// z), the same diagonal in every cube so that neighbouring cubes share their faces' splits.
constexpr std::array<std::array<int, 4>, 6> kTets = {
    {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}}};

class TetMesher {
 public:
  TetMesher(const ImplicitShape& shape, double cell) : cell_(cell) {
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (const RoundCone& c : shape.parts) {
      const double r = std::max(c.ra, c.rb);
      lo = lo.cwiseMin(c.a - Vec3::Constant(r)).cwiseMin(c.b - Vec3::Constant(r));
      hi = hi.cwiseMax(c.a + Vec3::Constant(r)).cwiseMax(c.b + Vec3::Constant(r));
    }
    origin_ = lo - Vec3::Constant(2.0 * cell);
    for (int k = 0; k < 3; ++k) n_[k] = static_cast<int>(std::ceil((hi[k] - lo[k]) / cell)) + 5;
    value_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
    for (int z = 0; z < n_[2]; ++z)
      for (int y = 0; y < n_[1]; ++y)
        for (int x = 0; x < n_[0]; ++x) {
          const double v = implicit_value(shape, point(x, y, z));
          value_[index(x, y, z)] = v == 0.0 ? 1e-12 : v;  // no corner exactly on the surface
        }
  }

  TriMesh run() {
    for (int z = 0; z + 1 < n_[2]; ++z)
      for (int y = 0; y + 1 < n_[1]; ++y)
        for (int x = 0; x + 1 < n_[0]; ++x) cube(x, y, z);
    TriMesh m;
    m.V.resize(static_cast<Eigen::Index>(verts_.size()), 3);
    for (std::size_t i = 0; i < verts_.size(); ++i)
      m.V.row(static_cast<Eigen::Index>(i)) = verts_[i];
    m.F.resize(static_cast<Eigen::Index>(faces_.size()), 3);
    for (std::size_t i = 0; i < faces_.size(); ++i)
      m.F.row(static_cast<Eigen::Index>(i)) << faces_[i][0], faces_[i][1], faces_[i][2];
    return m;
  }

 private:
  std::size_t index(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * n_[1] + y) * n_[0] + x;
  }
  Vec3 point(int x, int y, int z) const { return origin_ + cell_ * Vec3(x, y, z); }
  Vec3 point(std::size_t i) const {
    const int x = static_cast<int>(i % n_[0]);
    const int y = static_cast<int>((i / n_[0]) % n_[1]);
    const int z = static_cast<int>(i / (static_cast<std::size_t>(n_[0]) * n_[1]));
    return point(x, y, z);
  }

  // The surface vertex on grid edge (i, j), shared by every tetrahedron on that edge.
  int edge_vertex(std::size_t i, std::size_t j) {
    if (i > j) std::swap(i, j);
    const std::uint64_t key = (static_cast<std::uint64_t>(i) << 32) | j;
    const auto it = edge_vertex_.find(key);
    if (it != edge_vertex_.end()) return it->second;
    const double vi = value_[i], vj = value_[j];
    const double t = vi / (vi - vj);
    verts_.push_back(point(i) + t * (point(j) - point(i)));
    const int id = static_cast<int>(verts_.size()) - 1;
    edge_vertex_.emplace(key, id);
    return id;
  }

  // A triangle wound so that its normal points along `outward`.
  void triangle(int a, int b, int c, const Vec3& outward) {
    const Vec3 n = (verts_[b] - verts_[a]).cross(verts_[c] - verts_[a]);
    if (n.dot(outward) < 0.0) std::swap(b, c);
    faces_.push_back({a, b, c});
  }

  void cube(int x, int y, int z) {
    std::array<std::size_t, 8> corner;
    for (int k = 0; k < 8; ++k) corner[k] = index(x + (k & 1), y + ((k >> 1) & 1), z + (k >> 2));
    for (const auto& tet : kTets) {
      std::vector<std::size_t> in, out;
      for (int k : tet) (value_[corner[k]] < 0.0 ? in : out).push_back(corner[k]);
      if (in.empty() || out.empty()) continue;
      Vec3 outward = Vec3::Zero();
      for (std::size_t o : out)
        for (std::size_t i : in) outward += point(o) - point(i);
      if (in.size() == 1 || out.size() == 1) {
        const std::size_t apex = in.size() == 1 ? in[0] : out[0];
        const std::vector<std::size_t>& base = in.size() == 1 ? out : in;
        triangle(edge_vertex(apex, base[0]), edge_vertex(apex, base[1]), edge_vertex(apex, base[2]),
                 outward);
      } else {
        const int q0 = edge_vertex(in[0], out[0]), q1 = edge_vertex(in[0], out[1]);
        const int q2 = edge_vertex(in[1], out[1]), q3 = edge_vertex(in[1], out[0]);
        triangle(q0, q1, q2, outward);
        triangle(q0, q2, q3, outward);
      }
    }
  }

  double cell_;
  Vec3 origin_;
  std::array<int, 3> n_{};
  std::vector<double> value_;
  std::unordered_map<std::uint64_t, int> edge_vertex_;
  std::vector<Vec3> verts_;
  std::vector<std::array<int, 3>> faces_;
};

// Adds a left/right pair of round cones, mirrored in x.
void mirrored(ImplicitShape& s, const RoundCone& c) {
  s.parts.push_back(c);
  RoundCone m = c;
  m.a.x() = -m.a.x();
  m.b.x() = -m.b.x();
  s.parts.push_back(m);
}

// The point of a round cone's surface beyond its b end along its axis: where the tip is.
Vec3 tip_of(const RoundCone& c) { return c.b + c.rb * (c.b - c.a).normalized(); }

void mirrored_tip(ImplicitShape& s, const std::string& name, const RoundCone& c) {
  mirrored(s, c);
  const Vec3 t = tip_of(c);
  s.tips.push_back({name + "_1", t});
  s.tips.push_back({name + "_2", Vec3(-t.x(), t.y(), t.z())});
}

}  // namespace

double implicit_value(const ImplicitShape& shape, const Vec3& p) {
  double v = 1e300;
  for (const RoundCone& c : shape.parts) v = smooth_min(v, round_cone_value(c, p), shape.blend);
  return v;
}

TriMesh mesh_implicit(const ImplicitShape& shape, double cell) {
  const TriMesh raw = TetMesher(shape, cell).run();
  return make_working_mesh(repair_mesh(raw, "implicit shape").mesh).mesh;
}

ImplicitShape quadruped(double leg_radius, double ear_length) {
  // Built facing +z so that the mirrored parts (legs, ears) mirror in x, then turned to face +x.
  ImplicitShape s;
  s.blend = 0.06;
  const double lr = leg_radius;
  s.parts.push_back({{0, 1.0, -0.7}, {0, 1.05, 0.6}, 0.32, 0.34});  // body
  s.parts.push_back({{0, 1.2, 0.6}, {0, 1.6, 0.95}, 0.2, 0.14});    // neck
  const RoundCone head{{0, 1.65, 0.9}, {0, 1.5, 1.3}, 0.17, 0.1};   // head to snout
  s.parts.push_back(head);
  s.tips.push_back({"nose", tip_of(head)});
  const RoundCone tail{{0, 1.1, -0.95}, {0, 0.6, -1.35}, 0.06, 0.025};
  s.parts.push_back(tail);
  s.tips.push_back({"tail", tip_of(tail)});
  mirrored_tip(s, "ear", {{0.08, 1.78, 0.95}, {0.14, 1.78 + ear_length, 0.88}, 0.05, 0.015});
  mirrored_tip(s, "front_hoof", {{0.18, 0.95, 0.45}, {0.18, 0.8 * lr, 0.45}, lr, 0.8 * lr});
  mirrored_tip(s, "hind_hoof", {{0.18, 0.95, -0.5}, {0.18, 0.8 * lr, -0.5}, lr, 0.8 * lr});
  // Turn +z to +x about the up axis: (x, y, z) -> (z, y, -x).
  const auto turn = [](Vec3& p) { p = Vec3(p.z(), p.y(), -p.x()); };
  for (RoundCone& c : s.parts) {
    turn(c.a);
    turn(c.b);
  }
  for (auto& t : s.tips) turn(t.second);
  return s;
}

ImplicitShape standing_figure(double arm_gap, double arm_radius) {
  ImplicitShape s;
  s.blend = 0.03;
  mirrored_tip(s, "foot", {{0.12, 0.05, -0.02}, {0.12, 0.05, 0.16}, 0.06, 0.05});
  mirrored(s, {{0.12, 0.9, 0}, {0.12, 0.1, 0}, 0.1, 0.065});         // legs
  s.parts.push_back({{0, 1.0, 0}, {0, 1.42, 0}, 0.2, 0.22});         // torso
  s.parts.push_back({{-0.28, 1.5, 0}, {0.28, 1.5, 0}, 0.08, 0.08});  // shoulders
  s.parts.push_back({{0, 1.55, 0}, {0, 1.68, 0}, 0.06, 0.06});       // neck
  const RoundCone head{{0, 1.74, 0}, {0, 1.84, 0}, 0.12, 0.12};
  s.parts.push_back(head);
  s.tips.push_back({"head", tip_of(head)});
  // The hips are at |x| = 0.2 near y = 1; the hands hang beside them.
  const double hand_x = 0.2 + arm_gap + 0.055;
  mirrored(s, {{0.32, 1.48, 0}, {hand_x, 0.98, 0}, arm_radius, 0.8 * arm_radius});
  mirrored_tip(s, "hand", {{hand_x, 0.98, 0}, {hand_x, 0.84, 0.01}, 0.055, 0.04});
  return s;
}

ImplicitShape sitting_animal(double ear_length) {
  ImplicitShape s;
  s.blend = 0.03;
  s.parts.push_back({{0, 0.35, -0.1}, {0, 0.85, 0.05}, 0.34, 0.22});  // haunches to chest
  const RoundCone head{{0, 1.2, 0.1}, {0, 1.15, 0.32}, 0.18, 0.09};   // head to muzzle
  s.parts.push_back(head);
  s.tips.push_back({"muzzle", tip_of(head)});
  mirrored_tip(s, "ear", {{0.1, 1.32, 0.08}, {0.14, 1.32 + ear_length, 0.06}, 0.05, 0.012});
  mirrored(s, {{0.12, 0.75, 0.2}, {0.12, 0.08, 0.24}, 0.07, 0.06});  // front legs
  mirrored_tip(s, "front_paw", {{0.12, 0.05, 0.24}, {0.12, 0.05, 0.36}, 0.055, 0.045});
  mirrored(s, {{0.26, 0.3, -0.1}, {0.3, 0.1, 0.1}, 0.12, 0.07});  // hind legs
  mirrored_tip(s, "hind_foot", {{0.3, 0.06, 0.1}, {0.3, 0.05, 0.3}, 0.06, 0.045});
  s.parts.push_back({{0, 0.12, -0.3}, {0.3, 0.05, -0.38}, 0.05, 0.035});  // tail, curling
  const RoundCone tail_end{{0.3, 0.05, -0.38}, {0.5, 0.04, -0.1}, 0.035, 0.025};
  s.parts.push_back(tail_end);
  s.tips.push_back({"tail", tip_of(tail_end)});
  return s;
}

ImplicitShape fish() {
  ImplicitShape s;
  s.blend = 0.04;
  const RoundCone body{{0, 0, -0.6}, {0, 0, 0.45}, 0.14, 0.3};
  s.parts.push_back(body);
  s.tips.push_back({"mouth", tip_of(body)});
  s.parts.push_back({{0, 0, -0.55}, {0, 0, -0.75}, 0.12, 0.08});  // tail stem
  const RoundCone upper{{0, 0, -0.75}, {0, 0.35, -1.05}, 0.07, 0.02};
  const RoundCone lower{{0, 0, -0.75}, {0, -0.3, -1.0}, 0.07, 0.02};
  const RoundCone dorsal{{0, 0.25, 0.1}, {0, 0.58, -0.2}, 0.06, 0.015};
  for (const auto& [name, c] : {std::pair{"tail_upper", upper}, std::pair{"tail_lower", lower},
                                std::pair{"dorsal_fin", dorsal}}) {
    s.parts.push_back(c);
    s.tips.push_back({name, tip_of(c)});
  }
  mirrored_tip(s, "pectoral_fin", {{0.22, -0.1, 0.25}, {0.5, -0.25, 0.02}, 0.05, 0.015});
  return s;
}

}  // namespace ws::test
