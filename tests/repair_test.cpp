#include "wiresculpt/mesh/repair.h"

#include <gtest/gtest.h>

#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "support/mesh_checks.h"
#include "support/models.h"
#include "support/shapes.h"
#include "wiresculpt/core/error.h"
#include "wiresculpt/mesh/io.h"

namespace ws {
namespace {

using test::make_mesh;

// Outward-oriented unit-corner tetrahedron, offset by `o` and scaled by `s`.
TriMesh tetra(const Vec3& o = Vec3::Zero(), double s = 1.0) {
  return make_mesh({o, o + s * Vec3(1, 0, 0), o + s * Vec3(0, 1, 0), o + s * Vec3(0, 0, 1)},
                   {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
}

// Unit cube as 12 triangles with 3 vertices of their own each, as an STL file stores it.
TriMesh stl_cube() {
  const int quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                           {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
  const Vec3 c[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                     {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> f;
  for (const auto& q : quads) {
    for (const std::array<int, 3> t : {std::array<int, 3>{q[0], q[1], q[2]}, {q[0], q[2], q[3]}}) {
      const int base = static_cast<int>(v.size());
      for (int k : t) v.push_back(c[k]);
      f.push_back({base, base + 1, base + 2});
    }
  }
  return make_mesh(v, f);
}

TriMesh concat(const TriMesh& a, const TriMesh& b) {
  TriMesh m;
  m.V.resize(a.num_vertices() + b.num_vertices(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.num_faces() + b.num_faces(), 3);
  m.F << a.F, (b.F.array() + a.num_vertices()).matrix();
  return m;
}

std::size_t count_of(const RepairResult& r, const std::string& what) {
  for (const auto& a : r.repairs)
    if (a.what == what) return a.count;
  return 0;
}

RepairResult repair_all(const TriMesh& m) {
  RepairOptions o;
  o.keep_all_components = true;
  return repair_mesh(m, "fixture.obj", o);
}

// Every input vertex that survived sits where its repaired vertex is.
void expect_map_consistent(const TriMesh& in, const RepairResult& r, double tol) {
  ASSERT_EQ(static_cast<int>(r.input_to_repaired.size()), in.num_vertices());
  for (int i = 0; i < in.num_vertices(); ++i) {
    const int j = r.input_to_repaired[i];
    if (j < 0) continue;
    ASSERT_LT(j, r.mesh.num_vertices());
    EXPECT_LE((in.vertex(i) - r.mesh.vertex(j)).norm(), tol) << "input vertex " << i;
  }
}

TEST(Repair, CleanTetrahedronIsUnchanged) {
  const TriMesh m = tetra();
  const RepairResult r = repair_mesh(m, "tetra.obj");
  EXPECT_TRUE(r.repairs.empty());
  EXPECT_EQ(r.mesh.num_vertices(), 4);
  EXPECT_EQ(r.mesh.num_faces(), 4);
  EXPECT_EQ(r.components_in_input, 1);
  EXPECT_GT(test::signed_volume(r.mesh), 0.0);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(r.input_to_repaired[i], i);
}

TEST(Repair, WeldsStlStyleCubeToClosedGenusZero) {
  const TriMesh m = stl_cube();
  ASSERT_EQ(m.num_vertices(), 36);
  const RepairResult r = repair_mesh(m, "cube.stl");
  EXPECT_EQ(r.mesh.num_vertices(), 8);
  EXPECT_EQ(r.mesh.num_faces(), 12);
  EXPECT_EQ(count_of(r, "welded coincident vertices"), 28u);
  const MeshTopology t = mesh_topology(r.mesh);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.boundary_loops, 0);
  EXPECT_EQ(t.genus, 0);
  EXPECT_NEAR(test::signed_volume(r.mesh), 1.0, 1e-12);
  std::string why;
  EXPECT_TRUE(test::is_oriented_manifold(r.mesh, &why)) << why;
  expect_map_consistent(m, r, 0.0);
}

TEST(Repair, WeldToleranceIsRelativeToTheDiagonal) {
  TriMesh m = stl_cube();
  m.V *= 1000.0;  // diagonal ~1732: a 1e-7 relative tolerance is ~1.7e-4 in model units
  TriMesh jittered = m;
  for (int i = 0; i < m.num_vertices(); ++i) jittered.V(i, 0) += (i % 3) * 5e-5;
  const RepairResult near = repair_mesh(jittered, "cube.stl");
  EXPECT_EQ(near.mesh.num_vertices(), 8);
  expect_map_consistent(jittered, near, 2e-4);

  for (int i = 0; i < m.num_vertices(); ++i) m.V(i, 0) += i * 1e-2;  // far above tolerance
  // A tolerance too fine for the grid still welds exact copies.
  RepairOptions fine;
  fine.weld_tolerance = 1e-300;
  EXPECT_EQ(repair_mesh(stl_cube(), "cube.stl", fine).mesh.num_vertices(), 8);

  const RepairResult far = repair_all(m);
  EXPECT_EQ(count_of(far, "welded coincident vertices"), 0u);
  EXPECT_EQ(far.mesh.num_vertices(), 36);
}

TEST(Repair, RemovesDegenerateAndDuplicateFacesWithCounts) {
  TriMesh m = tetra();
  // Vertex 4 is the midpoint of edge 0-1: face (0, 4, 1) has zero area. Face (2, 2, 3) repeats a
  // vertex. Face 0 appears twice more, once reversed.
  m.V.conservativeResize(5, 3);
  m.V.row(4) << 0.5, 0, 0;
  m.F.conservativeResize(8, 3);
  m.F.row(4) << 0, 4, 1;
  m.F.row(5) << 2, 2, 3;
  m.F.row(6) << 0, 2, 1;
  m.F.row(7) << 1, 2, 0;
  const RepairResult r = repair_mesh(m, "fixture.obj");
  EXPECT_EQ(count_of(r, "removed degenerate faces"), 2u);
  EXPECT_EQ(count_of(r, "removed duplicate faces"), 2u);
  EXPECT_EQ(count_of(r, "removed unreferenced vertices"), 1u);  // the midpoint
  EXPECT_EQ(r.mesh.num_faces(), 4);
  EXPECT_EQ(r.mesh.num_vertices(), 4);
  EXPECT_EQ(r.input_to_repaired[4], -1);
  EXPECT_GT(test::signed_volume(r.mesh), 0.0);
  expect_map_consistent(m, r, 0.0);
}

TEST(Repair, RemovesUnreferencedVerticesAndMapsThemToMinusOne) {
  TriMesh m = tetra();
  m.V.conservativeResize(7, 3);
  m.V.row(4) << 5, 5, 5;
  m.V.row(5) << -3, 2, 1;
  m.V.row(6) << 0.25, 0.25, 0.25;
  // Reorder so unreferenced vertices sit between used ones.
  m.F = (m.F.array() == 3).select(6, m.F.array()).matrix();
  m.V.row(6) = m.V.row(3);
  m.V.row(3) << 9, 9, 9;
  const RepairResult r = repair_mesh(m, "fixture.obj");
  EXPECT_EQ(count_of(r, "removed unreferenced vertices"), 3u);
  EXPECT_EQ(r.mesh.num_vertices(), 4);
  EXPECT_EQ(r.input_to_repaired[3], -1);
  EXPECT_EQ(r.input_to_repaired[4], -1);
  EXPECT_EQ(r.input_to_repaired[5], -1);
  for (int i : {0, 1, 2, 6}) EXPECT_GE(r.input_to_repaired[i], 0);
  expect_map_consistent(m, r, 0.0);
}

TEST(Repair, FlippedFaceIsReoriented) {
  TriMesh m = tetra();
  std::swap(m.F(2, 1), m.F(2, 2));
  const RepairResult r = repair_mesh(m, "fixture.obj");
  EXPECT_EQ(count_of(r, "reoriented faces"), 1u);
  std::string why;
  EXPECT_TRUE(test::is_oriented_manifold(r.mesh, &why)) << why;
  EXPECT_NEAR(test::signed_volume(r.mesh), 1.0 / 6.0, 1e-12);
}

TEST(Repair, InsideOutClosedMeshEndsOutward) {
  TriMesh m = stl_cube();
  for (int f = 0; f < m.num_faces(); ++f) std::swap(m.F(f, 1), m.F(f, 2));
  ASSERT_LT(test::signed_volume(m), 0.0);
  const RepairResult r = repair_mesh(m, "cube.stl");
  EXPECT_EQ(count_of(r, "reoriented faces"), 12u);
  EXPECT_NEAR(test::signed_volume(r.mesh), 1.0, 1e-12);
  // Normals point away from the centre.
  const Eigen::MatrixX3d n = face_normals(r.mesh);
  for (int f = 0; f < r.mesh.num_faces(); ++f) {
    const Vec3 c = (r.mesh.vertex(r.mesh.F(f, 0)) + r.mesh.vertex(r.mesh.F(f, 1)) +
                    r.mesh.vertex(r.mesh.F(f, 2))) /
                   3.0;
    EXPECT_GT(n.row(f).dot((c - Vec3(0.5, 0.5, 0.5)).transpose()), 0.0) << "face " << f;
  }
}

TEST(Repair, KeepsLargestComponentByAreaUnlessAllAreKept) {
  // The small tetrahedron comes first and has more faces, so neither order nor face count picks it.
  TriMesh small = tetra(Vec3(5, 0, 0), 0.1);
  small = concat(small, tetra(Vec3(-5, 0, 0), 0.1));
  const TriMesh m = concat(small, tetra(Vec3::Zero(), 2.0));
  const RepairResult r = repair_mesh(m, "fixture.obj");
  EXPECT_EQ(r.components_in_input, 3);
  EXPECT_EQ(count_of(r, "removed small components"), 2u);
  EXPECT_EQ(r.mesh.num_faces(), 4);
  EXPECT_NEAR(surface_area(r.mesh), surface_area(tetra(Vec3::Zero(), 2.0)), 1e-12);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(r.input_to_repaired[i], -1);
  for (int i = 8; i < 12; ++i) EXPECT_GE(r.input_to_repaired[i], 0);
  expect_map_consistent(m, r, 0.0);

  const RepairResult all = repair_all(m);
  EXPECT_EQ(all.components_in_input, 3);
  EXPECT_EQ(count_of(all, "removed small components"), 0u);
  EXPECT_EQ(all.mesh.num_faces(), 12);
  EXPECT_EQ(all.mesh.num_vertices(), 12);
}

TEST(Repair, NonManifoldVertexOfTwoTetrahedraIsSplit) {
  // Two tetrahedra touching at vertex 0 only.
  const TriMesh m = make_mesh(
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}},
      {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}});
  const RepairResult r = repair_all(m);
  EXPECT_GE(count_of(r, "split non-manifold vertices"), 1u);
  EXPECT_EQ(r.mesh.num_vertices(), 8);
  EXPECT_EQ(r.mesh.num_faces(), 8);
  std::string why;
  EXPECT_TRUE(test::is_oriented_manifold(r.mesh, &why)) << why;
  const MeshTopology t = mesh_topology(r.mesh);
  EXPECT_EQ(t.components, 2);
  EXPECT_EQ(t.boundary_loops, 0);
  EXPECT_GT(test::signed_volume(r.mesh), 0.0);
  EXPECT_GE(r.input_to_repaired[0], 0);
  expect_map_consistent(m, r, 0.0);

  const RepairResult largest = repair_mesh(m, "fixture.obj");
  EXPECT_EQ(largest.mesh.num_faces(), 4);
  EXPECT_TRUE(test::is_oriented_manifold(largest.mesh, &why)) << why;
  EXPECT_GE(largest.input_to_repaired[0], 0);  // the shared vertex survives in either copy
}

TEST(Repair, BowtieOfTwoTrianglesIsSplit) {
  const TriMesh m =
      make_mesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}});
  const RepairResult r = repair_all(m);
  EXPECT_EQ(r.mesh.num_vertices(), 6);
  EXPECT_EQ(r.mesh.num_faces(), 2);
  std::string why;
  EXPECT_TRUE(test::is_oriented_manifold(r.mesh, &why)) << why;
}

TEST(Repair, EdgeSharedByThreeFacesBecomesManifold) {
  // Three triangles on edge 0-1 (a "book" of three pages).
  const TriMesh m = make_mesh({{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {-1, 1, 0}, {-1, -1, 0}},
                              {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  const RepairResult r = repair_all(m);
  EXPECT_GE(count_of(r, "split non-manifold edges"), 1u);
  EXPECT_EQ(r.mesh.num_faces(), 3);
  std::string why;
  EXPECT_TRUE(test::is_oriented_manifold(r.mesh, &why)) << why;
  EXPECT_NEAR(surface_area(r.mesh), surface_area(m), 1e-12);
  expect_map_consistent(m, r, 0.0);
}

TEST(Repair, TwoTetrahedraSharingAnEdgeBecomeManifold) {
  // Edge 0-1 has four faces.
  const TriMesh m = make_mesh(
      {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, 0.3, 1}, {0.5, -1, 0}, {0.5, -0.3, -1}},
      {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 1, 4}, {0, 5, 1}, {0, 4, 5}, {1, 5, 4}});
  const RepairResult r = repair_all(m);
  EXPECT_EQ(r.mesh.num_faces(), 8);
  std::string why;
  EXPECT_TRUE(test::is_oriented_manifold(r.mesh, &why)) << why;
  EXPECT_NEAR(surface_area(r.mesh), surface_area(m), 1e-12);
}

TEST(Repair, MobiusStripIsCutIntoAnOrientedStrip) {
  // A strip of n quads whose ends are glued with a half twist: not orientable.
  const int n = 24;
  std::vector<Vec3> v;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * std::numbers::pi * i / n;
    for (double s : {-0.3, 0.3}) {
      const double r = 1.0 + s * std::cos(t / 2);
      v.emplace_back(r * std::cos(t), r * std::sin(t), s * std::sin(t / 2));
    }
  }
  std::vector<std::array<int, 3>> f;
  for (int i = 0; i < n; ++i) {
    const int a = 2 * i, b = 2 * i + 1;
    const bool wrap = i == n - 1;
    const int c = wrap ? 1 : 2 * (i + 1), d = wrap ? 0 : 2 * (i + 1) + 1;  // twisted at the seam
    f.push_back({a, c, b});
    f.push_back({b, c, d});
  }
  const TriMesh m = make_mesh(v, f);
  const RepairResult r = repair_all(m);
  EXPECT_EQ(r.mesh.num_faces(), 2 * n);
  EXPECT_GT(r.mesh.num_vertices(), 2 * n);  // cut open along a seam
  std::string why;
  EXPECT_TRUE(test::is_oriented_manifold(r.mesh, &why)) << why;
  EXPECT_NEAR(surface_area(r.mesh), surface_area(m), 1e-12);
  expect_map_consistent(m, r, 0.0);
}

TEST(Repair, SingleTriangleIsKept) {
  const TriMesh m = make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}});
  const RepairResult r = repair_mesh(m, "one.obj");
  EXPECT_TRUE(r.repairs.empty());
  EXPECT_EQ(r.mesh.num_faces(), 1);
  EXPECT_EQ(r.mesh.num_vertices(), 3);
  EXPECT_EQ(mesh_topology(r.mesh).boundary_loops, 1);
}

TEST(Repair, ReportsEachRepairThroughProgress) {
  TriMesh m = concat(stl_cube(), tetra(Vec3(3, 0, 0), 0.1));
  std::vector<std::string> messages;
  Progress progress;
  progress.on_log = [&](LogLevel level, std::string_view s) {
    EXPECT_EQ(level, LogLevel::kInfo);
    messages.emplace_back(s);
  };
  const RepairResult r = repair_mesh(m, "fixture.obj", {}, progress);
  ASSERT_EQ(r.repairs.size(), 2u);
  ASSERT_EQ(messages.size(), r.repairs.size());
  for (std::size_t i = 0; i < messages.size(); ++i) {
    EXPECT_NE(messages[i].find(r.repairs[i].what), std::string::npos) << messages[i];
    EXPECT_NE(messages[i].find(std::to_string(r.repairs[i].count)), std::string::npos);
  }
  EXPECT_EQ(r.repairs[0].what, "welded coincident vertices");
  EXPECT_EQ(r.repairs[1].what, "removed small components");
}

// Runs repair and returns the InputError's problem text, checking it names the file.
std::string refusal(const TriMesh& m) {
  try {
    repair_mesh(m, "models/bad.obj");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "models/bad.obj");
    EXPECT_NE(std::string(e.what()).find("models/bad.obj"), std::string::npos);
    return e.problem();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

TEST(Repair, RefusesAllDegenerateFaces) {
  const TriMesh m = make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 1}, {1, 2, 2}});
  EXPECT_NE(refusal(m).find("no faces left after repair"), std::string::npos);
}

TEST(Repair, RefusesCoincidentPointsAsNoFacesLeft) {
  // All three corners weld into one point.
  const TriMesh m = make_mesh({{1, 1, 1}, {1, 1, 1}, {1, 1, 1}}, {{0, 1, 2}});
  EXPECT_NE(refusal(m).find("no faces left after repair"), std::string::npos);
}

TEST(Repair, RefusesZeroArea) {
  const TriMesh m = make_mesh({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}, {{0, 1, 2}, {1, 3, 2}});
  EXPECT_NE(refusal(m).find("zero area"), std::string::npos);
}

TEST(Repair, RefusesNonFiniteCoordinates) {
  TriMesh m = tetra();
  m.V(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(refusal(m).find("NaN"), std::string::npos);
  m = tetra();
  m.V(3, 0) = std::numeric_limits<double>::infinity();
  EXPECT_NE(refusal(m).find("infinite"), std::string::npos);
}

TEST(Repair, RefusesCoordinatesTooLargeToMeasure) {
  // Finite, but the diagonal overflows: it used to weld every corner into one and say the faces
  // were degenerate.
  TriMesh m = tetra();
  m.V *= 1e308;
  EXPECT_NE(refusal(m).find("coordinates too large"), std::string::npos);
  m = tetra();
  m.V *= 1e40;
  EXPECT_NE(refusal(m).find("coordinates too large"), std::string::npos);
  m = tetra();
  m.V *= 1e-40;
  EXPECT_NE(refusal(m).find("coordinates too small"), std::string::npos);
  for (double scale : {1e25, 1e-25}) {  // large or small, but measurable: repaired as it is
    m = tetra();
    m.V *= scale;
    EXPECT_EQ(repair_mesh(m, "t.obj").mesh.num_faces(), 4) << scale;
  }
}

TEST(Repair, RefusesOutOfRangeIndicesAndEmptyInput) {
  TriMesh m = tetra();
  m.F(1, 2) = 7;
  EXPECT_NE(refusal(m).find("refers to vertex 7"), std::string::npos);
  EXPECT_NE(refusal(TriMesh{}).find("no faces"), std::string::npos);
}

TEST(Repair, RejectsBadWeldTolerance) {
  RepairOptions o;
  o.weld_tolerance = -1.0;
  EXPECT_THROW(repair_mesh(tetra(), "t.obj", o), OptionError);
}

TEST(Repair, RandomSoupsNeverBreakIt) {
  // Random faces over few vertices, some coincident and some collinear: every kind of
  // non-manifold, non-orientable and degenerate configuration at once. Each result is either a
  // refusal or an oriented manifold mesh with a consistent vertex map.
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 300; ++trial) {
    const int nv = 4 + static_cast<int>(rng() % 12);
    const int nf = 1 + static_cast<int>(rng() % 40);
    std::vector<Vec3> v;
    std::uniform_int_distribution<int> coord(0, 3);  // a coarse lattice: many collinear triples
    for (int i = 0; i < nv; ++i) v.emplace_back(coord(rng), coord(rng), coord(rng));
    std::vector<std::array<int, 3>> f;
    std::uniform_int_distribution<int> pick(0, nv - 1);
    for (int i = 0; i < nf; ++i) f.push_back({pick(rng), pick(rng), pick(rng)});
    const TriMesh m = make_mesh(v, f);
    for (bool keep_all : {false, true}) {
      RepairOptions o;
      o.keep_all_components = keep_all;
      try {
        const RepairResult r = repair_mesh(m, "random.obj", o);
        std::string why;
        ASSERT_TRUE(test::is_oriented_manifold(r.mesh, &why)) << "trial " << trial << ": " << why;
        ASSERT_GT(r.mesh.num_faces(), 0);
        ASSERT_GT(surface_area(r.mesh), 0.0);
        expect_map_consistent(m, r, 0.0);
      } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "random.obj");
      }
    }
  }
}

TEST(Repair, StanfordBunnyOpenBecomesManifoldWithHolesKept) {
  WS_REQUIRE_SHARED_MODEL(path, "stanford_bunny_open_35947v.obj");
  const TriMesh m = read_mesh(path).mesh;
  ASSERT_EQ(m.num_vertices(), 35947);
  const RepairResult r = repair_mesh(m, path.string());
  EXPECT_EQ(r.mesh.num_vertices(), 34834);  // the used vertices
  EXPECT_EQ(count_of(r, "removed unreferenced vertices"), 35947u - 34834u);
  int removed = 0;
  for (int j : r.input_to_repaired) removed += j < 0 ? 1 : 0;
  EXPECT_EQ(removed, 35947 - 34834);
  std::string why;
  EXPECT_TRUE(test::is_oriented_manifold(r.mesh, &why)) << why;
  EXPECT_EQ(test::count_boundary_edges(r.mesh), 223);
  const MeshTopology t = mesh_topology(r.mesh);
  EXPECT_EQ(t.components, 1);
  EXPECT_GT(t.boundary_loops, 0);
  expect_map_consistent(m, r, 0.0);
}

}  // namespace
}  // namespace ws
