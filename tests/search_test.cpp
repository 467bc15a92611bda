#include "wiresculpt/route/search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "wiresculpt/core/error.h"
#include "wiresculpt/mesh/shapes.h"

namespace ws {
namespace {

// A unit sphere with smooth bumps of height h toward the given directions; returns the mesh and
// the vertex nearest each bump's tip.
struct Bumpy {
  TriMesh mesh;
  std::vector<int> tips;
};

Bumpy bumpy_sphere(const std::vector<Vec3>& dirs, double h = 0.6, int subdivisions = 4) {
  Bumpy b;
  b.mesh = shapes::icosphere(subdivisions);
  for (int v = 0; v < b.mesh.num_vertices(); ++v) {
    const Vec3 p = b.mesh.vertex(v).normalized();
    double r = 1.0;
    for (const Vec3& d : dirs)
      r += h * std::exp(-(p - d.normalized()).squaredNorm() / (2 * 0.12 * 0.12));
    b.mesh.V.row(v) = (r * p).transpose();
  }
  for (const Vec3& d : dirs) {
    int best = 0;
    for (int v = 1; v < b.mesh.num_vertices(); ++v)
      if (b.mesh.vertex(v).normalized().dot(d.normalized()) >
          b.mesh.vertex(best).normalized().dot(d.normalized()))
        best = v;
    b.tips.push_back(best);
  }
  return b;
}

const std::vector<Vec3> kSix{Vec3(1, 0, 0),  Vec3(-1, 0, 0), Vec3(0, 1, 0),
                             Vec3(0, -1, 0), Vec3(0, 0, 1),  Vec3(0, 0, -1)};

struct Fixture {
  Bumpy shape;
  SurfaceGraph graph;
  HeatGeodesics heat;
  SearchInput input;
  explicit Fixture(const std::vector<Vec3>& dirs)
      : shape(bumpy_sphere(dirs)), graph(shape.mesh), heat(shape.mesh) {
    input.mesh = &shape.mesh;
    input.graph = &graph;
    input.heat = &heat;
    input.sites = shape.tips;
    input.attraction = Eigen::VectorXd::Ones(shape.mesh.num_vertices());
    input.mean_edge_length = mean_edge_length(shape.mesh);
  }
};

void expect_valid_closed_wire(const WirePath& w, const SurfaceGraph& g, int n_sites,
                              double mean_edge) {
  ASSERT_GE(w.vertices.size(), 3u);
  EXPECT_EQ(w.vertices.front(), w.vertices.back());
  for (std::size_t i = 1; i < w.vertices.size(); ++i)
    ASSERT_GT(g.edge_length(w.vertices[i - 1], w.vertices[i]), 0.0) << "gap at " << i;
  std::vector<int> order = w.site_order;
  std::sort(order.begin(), order.end());
  std::vector<int> all(n_sites);
  for (int i = 0; i < n_sites; ++i) all[i] = i;
  EXPECT_EQ(order, all);
  EXPECT_EQ(static_cast<int>(w.piece_ends.size()), n_sites + 1);
  EXPECT_EQ(w.piece_ends.back(), static_cast<int>(w.vertices.size()) - 1);
  EXPECT_TRUE(std::is_sorted(w.piece_ends.begin(), w.piece_ends.end()));
  EXPECT_GT(w.length, 0.0);
  // The heat-method distance to the wire vanishes on it, up to the method's smoothing (the
  // distance is shifted to zero at its nearest source only): within one edge length.
  for (int v : w.vertices) EXPECT_LT(w.distance[v], mean_edge);
}

TEST(Search, EveryCandidateIsClosedAndVisitsEverySite) {
  Fixture fx(kSix);
  SearchOptions opt;
  opt.threads = 1;
  const std::vector<WirePath> wires = multi_path_search(fx.input, opt);
  ASSERT_GE(wires.size(), 2u);
  EXPECT_LE(static_cast<int>(wires.size()), opt.beam_width);
  for (const WirePath& w : wires)
    expect_valid_closed_wire(w, fx.graph, 6, fx.input.mean_edge_length);
  for (std::size_t i = 1; i < wires.size(); ++i) EXPECT_LE(wires[i - 1].score(), wires[i].score());
  // The wire passes through every site vertex.
  for (const WirePath& w : wires)
    for (int tip : fx.shape.tips)
      EXPECT_NE(std::find(w.vertices.begin(), w.vertices.end(), tip), w.vertices.end());
}

TEST(Search, CandidatesAreDistinct) {
  Fixture fx(kSix);
  const std::vector<WirePath> wires = multi_path_search(fx.input, SearchOptions{});
  std::set<std::vector<int>> orders;
  for (const WirePath& w : wires) orders.insert(w.site_order);
  EXPECT_EQ(orders.size(), wires.size());
}

TEST(Search, ResultDoesNotDependOnThreadCount) {
  Fixture fx(kSix);
  SearchOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const auto a = multi_path_search(fx.input, one);
  const auto b = multi_path_search(fx.input, two);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].vertices, b[i].vertices);
    EXPECT_EQ(a[i].warped_length, b[i].warped_length);
  }
}

TEST(Search, SiteEdgesMakeVisitsGoAcrossTheTip) {
  Fixture fx(kSix);
  SearchOptions opt;
  const auto wires = multi_path_search(fx.input, opt);
  // Around each tip, the way in and the way out are different vertices: the wire does not run
  // back over itself where it visits an extremity.
  const WirePath& w = wires.front();
  for (std::size_t k = 1; k + 1 < w.piece_ends.size(); ++k) {
    const int tip = fx.shape.tips[w.site_order[k]];
    const auto at = std::find(w.vertices.begin(), w.vertices.end(), tip) - w.vertices.begin();
    std::set<int> before(w.vertices.begin() + std::max<long>(0, at - 6), w.vertices.begin() + at);
    int repeated = 0;
    for (long i = at + 1; i < std::min<long>(at + 7, static_cast<long>(w.vertices.size())); ++i)
      repeated += before.count(w.vertices[i]);
    EXPECT_EQ(repeated, 0) << "site " << w.site_order[k];
  }
}

TEST(Search, TourBaselineVisitsEverySite) {
  Fixture fx(kSix);
  const WirePath w = tour_search(fx.input, SearchOptions{});
  expect_valid_closed_wire(w, fx.graph, 6, fx.input.mean_edge_length);
}

TEST(Search, SingleSiteGivesALoop) {
  Fixture fx({Vec3(0, 1, 0)});
  const auto wires = multi_path_search(fx.input, SearchOptions{});
  ASSERT_EQ(wires.size(), 1u);
  expect_valid_closed_wire(wires[0], fx.graph, 1, fx.input.mean_edge_length);
}

TEST(Search, InvalidOptionsAreRefused) {
  Fixture fx({Vec3(0, 1, 0), Vec3(0, -1, 0)});
  SearchOptions o;
  o.k_nearest = 0;
  EXPECT_THROW(multi_path_search(fx.input, o), OptionError);
  o = {};
  o.repulsion.a_star = 2.0;
  EXPECT_THROW(multi_path_search(fx.input, o), OptionError);
}

}  // namespace
}  // namespace ws
