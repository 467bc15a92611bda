#include "wiresculpt/fabricate/contacts.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <unordered_map>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/union_find.h"

namespace ws {

void ContactOptions::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw OptionError("contacts: " + what);
  };
  require(std::isfinite(diameter_mm) && diameter_mm > 0.0,
          "diameter_mm must be positive, got " + std::to_string(diameter_mm));
  require(std::isfinite(min_separation_factor) && min_separation_factor >= 1.0,
          "min_separation_factor must be >= 1, got " + std::to_string(min_separation_factor));
  require(
      std::isfinite(sample_spacing_factor) && sample_spacing_factor > 0.0 &&
          sample_spacing_factor <= 0.25,
      "sample_spacing_factor must be in (0, 0.25], got " + std::to_string(sample_spacing_factor));
  require(max_samples >= 16, "max_samples must be >= 16, got " + std::to_string(max_samples));
}

namespace {

// The steps of find_contacts over one curve: sample it, find close sample pairs in a grid, group
// neighbouring pairs, refine each group's minima to touching places, and merge duplicates.
class ContactFinder {
 public:
  ContactFinder(const ClosedBSpline& mm, const ContactOptions& options)
      : mm_(mm),
        d_(options.diameter_mm),
        total_(mm.length()),
        period_(mm.period()),
        min_sep_(options.min_separation_factor * options.diameter_mm) {
    const double h_max = options.sample_spacing_factor * d_;
    const double want = std::ceil(total_ / h_max);
    if (want > options.max_samples) {
      throw OptionError("contacts: the wire is " + std::to_string(total_) +
                        " mm long, which needs " + std::to_string(static_cast<long long>(want)) +
                        " samples at a quarter of its diameter, more than max_samples = " +
                        std::to_string(options.max_samples));
    }
    m_ = std::max(16, static_cast<int>(want));
    h_ = total_ / m_;
    t_ = mm.parameters_by_arc_length(m_);
    X_.resize(m_, 3);
    for (int k = 0; k < m_; ++k) X_.row(k) = mm.evaluate(t_[k]).transpose();
  }

  std::vector<Contact> run() {
    close_pairs();
    std::vector<Contact> out;
    if (pairs_.empty()) return out;
    for (const std::vector<int>& minima : minima_per_set()) {
      for (const std::array<double, 3>& k : touching_places(minima)) add_contact(k, out);
    }
    std::sort(out.begin(), out.end(), [](const Contact& a, const Contact& b) {
      return a.arc_a_mm != b.arc_a_mm ? a.arc_a_mm < b.arc_a_mm : a.arc_b_mm < b.arc_b_mm;
    });
    return unique_places(out);
  }

 private:
  static constexpr int kWindow = 3;              // samples either side searched when refining
  static constexpr int kMaxRefinePerSet = 4096;  // a bound on the work in one huge set

  int wrap_index(long long k) const { return static_cast<int>(((k % m_) + m_) % m_); }
  // Sample k's parameter, unwrapped for any integer k (t increases by the period per loop).
  double t_at(long long k) const {
    const long long loops = (k >= 0 ? k : k - m_ + 1) / m_;
    return t_[wrap_index(k)] + static_cast<double>(loops) * period_;
  }
  double dist2(int i, int j) const { return (X_.row(i) - X_.row(j)).squaredNorm(); }
  double pair_dist2(int p) const { return dist2(pairs_[p].first, pairs_[p].second); }
  int index_separation(int i, int j) const {
    const int a = std::abs(i - j);
    return std::min(a, m_ - a);
  }
  double gap_at(double a, double b) const { return (mm_.evaluate(a) - mm_.evaluate(b)).norm(); }

  // Step 1: sample pairs closer than d + h and a little less than min_sep apart along the wire
  // (rule (3) is checked again on the refined pairs), from a uniform grid of cells of that size.
  void close_pairs() {
    const int min_index_sep = std::max(1, static_cast<int>(std::floor(min_sep_ / h_)) - 2);
    const double r = d_ + h_, r2 = r * r;
    const Vec3 lo = X_.colwise().minCoeff().transpose();
    auto cell_of = [&](int k, int axis) {
      return static_cast<std::int64_t>(std::floor((X_(k, axis) - lo[axis]) / r));
    };
    auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
      return (x << 42) | (y << 21) | z;  // every cell coordinate is in [0, 2^21) (see below)
    };
    // Cell coordinates are packed in 21 bits each; the extent in cells is at most L / d < m, so
    // only a curve needing millions of samples could overflow: refuse it rather than mis-hash.
    for (int a = 0; a < 3; ++a) {
      if ((X_.col(a).maxCoeff() - lo[a]) / r >= (1 << 21) - 2) {
        throw OptionError("contacts: the curve is too large relative to the wire's diameter");
      }
    }
    std::vector<std::pair<std::int64_t, int>> cells(static_cast<size_t>(m_));
    for (int k = 0; k < m_; ++k) cells[k] = {key(cell_of(k, 0), cell_of(k, 1), cell_of(k, 2)), k};
    std::sort(cells.begin(), cells.end());
    for (int i = 0; i < m_; ++i) {
      const std::int64_t cx = cell_of(i, 0), cy = cell_of(i, 1), cz = cell_of(i, 2);
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dz = -1; dz <= 1; ++dz) {
            if (cx + dx < 0 || cy + dy < 0 || cz + dz < 0) continue;
            const std::int64_t k = key(cx + dx, cy + dy, cz + dz);
            auto it = std::lower_bound(cells.begin(), cells.end(), std::make_pair(k, -1));
            for (; it != cells.end() && it->first == k; ++it) {
              const int j = it->second;
              if (j <= i || index_separation(i, j) < min_index_sep) continue;
              if (dist2(i, j) < r2) pairs_.emplace_back(i, j);
            }
          }
    }
    std::sort(pairs_.begin(), pairs_.end());
  }

  // Step 2: connected sets of neighbouring index pairs (8-neighbourhood, indices cyclic); per
  // set, in the order of its smallest pair, the pairs that are local minima of the distance,
  // best first.
  std::vector<std::vector<int>> minima_per_set() const {
    auto pair_key = [this](int i, int j) {
      if (i > j) std::swap(i, j);
      return static_cast<std::int64_t>(i) * m_ + j;
    };
    std::unordered_map<std::int64_t, int> index_of;
    index_of.reserve(pairs_.size() * 2);
    for (size_t p = 0; p < pairs_.size(); ++p)
      index_of[pair_key(pairs_[p].first, pairs_[p].second)] = static_cast<int>(p);
    UnionFind sets(static_cast<int>(pairs_.size()));
    std::vector<char> is_min(pairs_.size(), 0);
    for (size_t p = 0; p < pairs_.size(); ++p) {
      const auto [i, j] = pairs_[p];
      const double dij = dist2(i, j);
      bool local_min = true;
      for (int di = -1; di <= 1; ++di)
        for (int dj = -1; dj <= 1; ++dj) {
          if (di == 0 && dj == 0) continue;
          const int a = wrap_index(i + di), b = wrap_index(j + dj);
          if (a == b) {
            local_min = false;
            continue;
          }
          if (dist2(a, b) < dij) local_min = false;
          auto it = index_of.find(pair_key(a, b));
          if (it != index_of.end()) sets.unite(static_cast<int>(p), it->second);
        }
      is_min[p] = local_min;
    }
    std::unordered_map<int, std::vector<int>> minima;
    std::vector<int> roots;
    for (size_t p = 0; p < pairs_.size(); ++p) {
      if (!is_min[p]) continue;
      const int root = sets.find(static_cast<int>(p));
      auto [it, fresh] = minima.try_emplace(root);
      if (fresh) roots.push_back(root);
      it->second.push_back(static_cast<int>(p));
    }
    std::sort(roots.begin(), roots.end());
    std::vector<std::vector<int>> out;
    for (int root : roots) {
      std::vector<int> cand = std::move(minima[root]);
      std::stable_sort(cand.begin(), cand.end(),
                       [&](int p, int q) { return pair_dist2(p) < pair_dist2(q); });
      out.push_back(std::move(cand));
    }
    return out;
  }

  // Refines a sampled pair to a local minimum of the distance by alternating closest-point
  // projections; false when it slid to the end of its window (downhill out of it: then it is
  // not a local minimum here, and is found from its own samples if it is one).
  bool refine(int i, int j, double& ta, double& tb) const {
    const double a_lo = t_at(i - kWindow), a_hi = t_at(i + kWindow);
    const double b_lo = t_at(j - kWindow), b_hi = t_at(j + kWindow);
    ta = t_[i];
    tb = t_[j];
    for (int it = 0; it < 200; ++it) {
      const double na = mm_.closest_parameter(mm_.evaluate(tb), a_lo, a_hi);
      const double nb = mm_.closest_parameter(mm_.evaluate(na), b_lo, b_hi);
      const double change = (mm_.evaluate(na) - mm_.evaluate(ta)).norm() +
                            (mm_.evaluate(nb) - mm_.evaluate(tb)).norm();
      ta = na;
      tb = nb;
      if (change <= 1e-12 * d_) break;
    }
    auto near = [&](double u, double v) {
      const double diff = std::fmod(std::abs(u - v), period_);
      return std::min(diff, period_ - diff) < 1e-9;
    };
    return !(near(ta, a_lo) || near(ta, a_hi) || near(tb, b_lo) || near(tb, b_hi));
  }

  // Arc length from t = 0 of parameter x (any real), from the samples' parameters: exact at the
  // samples, linear in t between them.
  double arc_of(double x) const {
    x -= period_ * std::floor(x / period_);
    const int k = static_cast<int>(std::upper_bound(t_.data(), t_.data() + m_, x) - t_.data()) - 1;
    const double t1 = k + 1 < m_ ? t_[k + 1] : period_;
    return (k + (x - t_[k]) / (t1 - t_[k])) * h_;
  }

  // Whether two pairs are the same touching place: the straight path between them in parameter
  // space (either way round, as a pair is unordered) stays among pairs closer than d and at
  // least min_sep apart along the wire, checked at steps of about one sample.
  bool same_place(double a1, double b1, double a2, double b2) const {
    const double dt = period_ / m_;
    auto nearest = [&](double x, double ref) {
      return ref + (x - ref) - period_ * std::round((x - ref) / period_);
    };
    auto touching_path = [&](double x2, double y2) {
      x2 = nearest(x2, a1);
      y2 = nearest(y2, b1);
      const int steps = std::min(
          100000,
          1 + static_cast<int>(std::ceil(std::max(std::abs(x2 - a1), std::abs(y2 - b1)) / dt)));
      for (int k = 0; k <= steps; ++k) {
        const double u = static_cast<double>(k) / steps;
        const double x = (1.0 - u) * a1 + u * x2, y = (1.0 - u) * b1 + u * y2;
        if (!(gap_at(x, y) < d_)) return false;
        const double sep = std::abs(arc_of(x) - arc_of(y));
        if (std::min(sep, total_ - sep) < min_sep_) return false;
      }
      return true;
    };
    return touching_path(a2, b2) || touching_path(b2, a2);
  }

  // Step 3: one (t_a, t_b, gap) per touching place in a set: its sampled minima best first, each
  // refined unless it already lies in the touching place of one kept (pairs a little farther
  // than d apart join a set without touching, so one set may hold several places).
  std::vector<std::array<double, 3>> touching_places(const std::vector<int>& minima) const {
    std::vector<std::array<double, 3>> kept;
    int refined = 0;
    for (int c : minima) {
      if (refined >= kMaxRefinePerSet) break;
      const auto [i, j] = pairs_[c];
      bool known = false;
      if (dist2(i, j) < d_ * d_) {
        for (const auto& k : kept) known = known || same_place(k[0], k[1], t_[i], t_[j]);
      }
      if (known) continue;
      double ta = 0.0, tb = 0.0;
      ++refined;
      if (!refine(i, j, ta, tb)) continue;
      const double gap = gap_at(ta, tb);
      if (!(gap < d_)) continue;
      bool merged = false;
      for (auto& k : kept) {
        if (same_place(k[0], k[1], ta, tb)) {
          if (gap < k[2]) k = {ta, tb, gap};
          merged = true;
          break;
        }
      }
      if (!merged) kept.push_back({ta, tb, gap});
    }
    return kept;
  }

  // A touching place as a contact, ordered by arc length, unless rule (3) rejects it.
  void add_contact(const std::array<double, 3>& k, std::vector<Contact>& out) const {
    double best_a = k[0], best_b = k[1];
    double arc_a = mm_.length(0.0, best_a), arc_b = mm_.length(0.0, best_b);
    if (arc_b < arc_a) {
      std::swap(arc_a, arc_b);
      std::swap(best_a, best_b);
    }
    const double separation = std::min(arc_b - arc_a, total_ - (arc_b - arc_a));
    if (separation < min_sep_) return;
    Contact c;
    c.t_a = best_a;
    c.t_b = best_b;
    c.arc_a_mm = arc_a;
    c.arc_b_mm = arc_b;
    c.separation_mm = separation;
    c.position_a_mm = mm_.evaluate(best_a);
    c.position_b_mm = mm_.evaluate(best_b);
    c.midpoint_mm = 0.5 * (c.position_a_mm + c.position_b_mm);
    c.gap_mm = k[2];
    out.push_back(c);
  }

  // Step 4: two sets refined to the same place (possible where sampling splits a set): keep the
  // closer one.
  std::vector<Contact> unique_places(const std::vector<Contact>& sorted) const {
    std::vector<Contact> unique;
    for (const Contact& c : sorted) {
      bool dup = false;
      for (Contact& u : unique) {
        if (std::abs(u.arc_a_mm - c.arc_a_mm) < 2.0 * h_ &&
            std::abs(u.arc_b_mm - c.arc_b_mm) < 2.0 * h_) {
          if (c.gap_mm < u.gap_mm) u = c;
          dup = true;
        }
      }
      if (!dup) unique.push_back(c);
    }
    return unique;
  }

  const ClosedBSpline& mm_;
  const double d_, total_, period_, min_sep_;
  int m_ = 0;
  double h_ = 0.0;
  Eigen::VectorXd t_;
  Eigen::MatrixX3d X_;
  std::vector<std::pair<int, int>> pairs_;  // i < j
};

}  // namespace

std::vector<Contact> find_contacts(const ClosedBSpline& mm, const ContactOptions& options) {
  options.validate();
  mm.validate();
  return ContactFinder(mm, options).run();
}

}  // namespace ws
