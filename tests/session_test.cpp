// The live session (pipeline/session.h): stages re-run only when stale, a cancelled update changes
// nothing, and the edits of a chosen candidate keep the wire one closed wire through the surface,
// touch only the pieces they say, and undo and redo exactly.
#include "wiresculpt/pipeline/session.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>

#include "support/models.h"
#include "wiresculpt/core/error.h"
#include "wiresculpt/mesh/io.h"
#include "wiresculpt/pipeline/documents.h"
#include "wiresculpt/pipeline/model.h"

namespace ws {
namespace {

// Quick options: a coarse working mesh and a narrow beam (the session's behaviour, not the
// wires' quality, is what these tests look at).
nlohmann::json quick() { return {{"resolution", 80}, {"M", 4}, {"K", 3}, {"max-sites", 8}}; }

Session& spot_session() {
  static Session* s = [] {
    auto* session = new Session;
    session->open(test::bundled_spot(), quick());
    session->update();
    return session;
  }();
  return *s;
}

std::string stage_list(const StageSet& s) {
  std::string out;
  for (const std::string& n : stage_names(s)) out += (out.empty() ? "" : ",") + n;
  return out;
}

// The edited wire is one closed path of adjacent working-mesh vertices.
void expect_closed_surface_wire(const Session& s) {
  const Candidate& c = s.edited().candidate;
  const std::vector<int>& v = c.path.vertices;
  ASSERT_GE(v.size(), 4u);
  EXPECT_EQ(v.front(), v.back());
  const TriMesh& mesh = s.model().working.mesh;
  const SurfaceGraph graph(mesh);
  for (std::size_t i = 1; i < v.size(); ++i)
    if (v[i] != v[i - 1]) EXPECT_GE(graph.edge_length(v[i - 1], v[i]), 0.0) << "at " << i;
  EXPECT_TRUE(c.fit.spline.control_points.allFinite());
  EXPECT_GT(c.metrics.wire_length, 0.0);
}

double distance_to_samples(const Eigen::MatrixX3d& samples, const Vec3& p) {
  double best = INFINITY;
  for (int i = 0; i < samples.rows(); ++i)
    best = std::min(best, (samples.row(i).transpose() - p).norm());
  return best;
}

double distance_to_points(const Eigen::MatrixX3d& pts, const Vec3& p) {
  return distance_to_samples(pts, p);
}

TEST(Session, SetMarksOnlyDownstreamStagesStale) {
  Session s;
  s.open(test::bundled_spot(), quick());
  EXPECT_EQ(stage_list(s.set({{"lambda", 2.0}})), "ranking");
  EXPECT_EQ(stage_list(s.set({{"sigma", 3.0}})), "ranking");
  EXPECT_EQ(stage_list(s.set({{"smoothness", 20.0}})), "splines");
  EXPECT_EQ(stage_list(s.set({{"tolerance", 0.5}})), "splines");
  EXPECT_EQ(stage_list(s.set({{"a", 1.5}})), "attraction,search,ranking,splines");
  EXPECT_EQ(stage_list(s.set({{"a-star", 1.5}})), "search,ranking,splines");
  EXPECT_EQ(stage_list(s.set({{"K", 4}})), "search,ranking,splines");
  EXPECT_EQ(stage_list(s.set({{"view", {"left"}}})),
            "feature lines,attraction,search,ranking,splines");
  EXPECT_EQ(stage_list(s.set({{"proximity", 0.1}})), "landmarks,search,ranking,splines");
  EXPECT_EQ(s.set({{"resolution", 90}}).count(), static_cast<std::size_t>(kNumStages));
  EXPECT_TRUE(s.set({{"lambda", 2.0}}).none()) << "setting a value it already has changes nothing";
}

TEST(Session, BadOptionsAreRefusedByKeyAndChangeNothing) {
  Session s;
  s.open(test::bundled_spot(), quick());
  const nlohmann::json before = to_json(s.params());
  for (const nlohmann::json& bad :
       {nlohmann::json{{"a", 3.0}}, nlohmann::json{{"K", 0}}, nlohmann::json{{"nope", 1}},
        nlohmann::json{{"view", {"sideways"}}}, nlohmann::json{{"lambda", 1.0}, {"M", "ten"}}}) {
    try {
      s.set(bad);
      ADD_FAILURE() << bad.dump() << " was accepted";
    } catch (const OptionError& e) {
      EXPECT_FALSE(e.key().empty()) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(e.key(), 0), 0u) << e.what();
    }
    EXPECT_EQ(to_json(s.params()), before) << bad.dump();
  }
}

// The session runs on the working mesh only: nothing of the input's size stays in memory once it
// is made, but the input's size is still reported.
TEST(Session, KeepsOnlyTheWorkingMeshOfTheModel) {
  const Session& s = spot_session();
  const Model& m = s.model();
  EXPECT_EQ(m.input.mesh.num_vertices(), 0);
  EXPECT_EQ(m.repaired.mesh.num_vertices(), 0);
  EXPECT_TRUE(m.repaired.input_to_repaired.empty());
  const ReadResult read = read_mesh(test::bundled_spot());
  EXPECT_EQ(m.num_input_vertices(), read.mesh.num_vertices());
  EXPECT_EQ(m.input_triangles, read.mesh.num_faces());
  EXPECT_GT(m.working.mesh.num_vertices(), 0);
  // A command that keeps them (the default) has them.
  const Model kept = load_model(test::bundled_spot());
  EXPECT_EQ(kept.input.mesh.num_vertices(), read.mesh.num_vertices());
  EXPECT_GT(kept.repaired.mesh.num_vertices(), 0);
}

TEST(Session, UpdateReRunsOnlyTheStaleStagesAndMatchesAFreshRun) {
  Session s;
  s.open(test::bundled_spot(), quick());
  s.update();
  const nlohmann::json first = candidate_json(s.candidates()[0], 1);
  s.set({{"lambda", 3.0}});
  s.update();
  ASSERT_EQ(s.timings().size(), 1u);
  EXPECT_EQ(s.timings()[0].stage, "ranking");
  // The same options from scratch give the same candidates.
  Session fresh;
  nlohmann::json o = quick();
  o["lambda"] = 3.0;
  fresh.open(test::bundled_spot(), o);
  fresh.update();
  ASSERT_EQ(fresh.candidates().size(), s.candidates().size());
  for (std::size_t i = 0; i < s.candidates().size(); ++i)
    EXPECT_EQ(candidate_json(s.candidates()[i], 1), candidate_json(fresh.candidates()[i], 1));
  s.set({{"lambda", 1.0}});
  s.update();
  EXPECT_EQ(candidate_json(s.candidates()[0], 1), first);
  // A new attraction re-weights the same feature lines: the same as a fresh run with it.
  s.set({{"a", 1.5}});
  s.update();
  EXPECT_EQ(s.timings().front().stage, "attraction");
  Session fresh_a;
  nlohmann::json oa = quick();
  oa["a"] = 1.5;
  fresh_a.open(test::bundled_spot(), oa);
  fresh_a.update();
  EXPECT_EQ(candidate_json(s.candidates()[0], 1), candidate_json(fresh_a.candidates()[0], 1));
}

TEST(Session, ACancelledUpdateLeavesTheSessionAsItWas) {
  Session s;
  s.open(test::bundled_spot(), quick());
  s.update();
  const nlohmann::json before = candidate_json(s.candidates()[0], 1);
  s.set({{"K", 2}});
  std::atomic<bool> cancel{false};
  Progress p;
  p.cancel = &cancel;
  p.on_progress = [&](std::string_view stage, double) {
    if (stage == "search") cancel = true;
  };
  EXPECT_THROW(s.update(p), Cancelled);
  EXPECT_TRUE(s.stale().test(static_cast<int>(Stage::kSearch)));
  EXPECT_EQ(s.params().generate.search.k_nearest, 2);
  s.set({{"K", 3}});
  s.update();
  EXPECT_EQ(candidate_json(s.candidates()[0], 1), before);
}

TEST(SessionEdit, DragPassesThroughThePointAndKeepsOtherPieces) {
  Session& s = spot_session();
  s.select(1);
  const EditableWire before = s.edited().wire;
  const double lbar = s.mean_edge_length();
  // A surface point near the wire but not on it: a vertex a few edges from the path.
  const TriMesh& mesh = s.model().working.mesh;
  const std::vector<int>& path = s.edited().candidate.path.vertices;
  const Vec3 on = mesh.vertex(path[path.size() / 3]);
  int target = -1;
  for (int v = 0; v < mesh.num_vertices() && target < 0; ++v) {
    const double d = distance_to_points(s.edited().candidate.path_points, mesh.vertex(v));
    if (d > 4 * lbar && d < 6 * lbar && (mesh.vertex(v) - on).norm() < 8 * lbar) target = v;
  }
  ASSERT_GE(target, 0);
  const Vec3 point = mesh.vertex(target);
  s.drag(point);
  expect_closed_surface_wire(s);
  EXPECT_LE(distance_to_points(s.edited().candidate.path_points, point), 0.5 * lbar);
  EXPECT_LE(distance_to_samples(s.edited().candidate.samples, point), 0.5 * lbar);
  // One piece became two; every other piece is as it was.
  const EditableWire& after = s.edited().wire;
  EXPECT_EQ(after.num_pieces(), before.num_pieces() + 1);
  int same = 0;
  for (const WirePiece& p : after.pieces)
    for (const WirePiece& q : before.pieces) same += p.vertices == q.vertices;
  EXPECT_EQ(same, before.num_pieces() - 1);
  // Undo gives back the candidate exactly; redo the edit.
  const nlohmann::json edited = candidate_json(s.edited().candidate, 1);
  s.undo();
  EXPECT_EQ(candidate_json(s.edited().candidate, 1), candidate_json(s.candidates()[0], 1));
  s.redo();
  EXPECT_EQ(candidate_json(s.edited().candidate, 1), edited);
  EXPECT_EQ(s.edited().edits.size(), 1u);
  EXPECT_EQ(s.edited().edits[0].op, "drag");
}

TEST(SessionEdit, AddAndRemoveASite) {
  Session& s = spot_session();
  s.select(2);
  const int sites = s.edited().candidate.metrics.sites_total;
  const TriMesh& mesh = s.model().working.mesh;
  // A vertex far from the wire.
  int far = 0;
  double far_d = 0.0;
  for (int v = 0; v < mesh.num_vertices(); v += 7) {
    const double d = distance_to_points(s.edited().candidate.path_points, mesh.vertex(v));
    if (d > far_d) far_d = d, far = v;
  }
  s.add_site(mesh.vertex(far));
  expect_closed_surface_wire(s);
  EXPECT_EQ(s.edited().candidate.metrics.sites_total, sites + 1);
  EXPECT_EQ(s.edited().candidate.metrics.sites_visited, sites + 1);
  EXPECT_LE(distance_to_points(s.edited().candidate.path_points, mesh.vertex(far)),
            0.5 * s.mean_edge_length());
  const int added = static_cast<int>(s.edited().wire.sites.size()) - 1;
  s.remove_site(added);
  expect_closed_surface_wire(s);
  EXPECT_EQ(s.edited().candidate.metrics.sites_total, sites);
  // A site that does not exist, or was removed, is refused and changes nothing.
  const nlohmann::json now = candidate_json(s.edited().candidate, 2);
  EXPECT_THROW(s.remove_site(added), OptionError);
  EXPECT_THROW(s.remove_site(999), OptionError);
  EXPECT_THROW(s.add_site(Vec3(100, 100, 100)), OptionError);  // off the surface
  EXPECT_EQ(candidate_json(s.edited().candidate, 2), now);
  s.undo();
  s.undo();
  EXPECT_EQ(candidate_json(s.edited().candidate, 2), candidate_json(s.candidates()[1], 2));
  EXPECT_THROW(s.undo(), OptionError);
}

TEST(SessionEdit, MoveStartAndSmoothness) {
  Session& s = spot_session();
  s.select(1);
  const double length = s.edited().candidate.metrics.wire_length;
  const Vec3 start = s.edited().candidate.path_points.row(0).transpose();
  s.move_start(0.25 * length);
  expect_closed_surface_wire(s);
  const Vec3 moved = s.edited().candidate.path_points.row(0).transpose();
  EXPECT_GT((moved - start).norm(), 2 * s.mean_edge_length());
  EXPECT_NEAR(s.edited().candidate.metrics.wire_length, length, 0.05 * length);
  s.set_smoothness(200.0);
  EXPECT_EQ(s.edited().smoothness, 200.0);
  EXPECT_LT(s.edited().candidate.metrics.wire_length, length);  // a smoother wire is shorter
  EXPECT_THROW(s.set_smoothness(-1.0), OptionError);
}

TEST(SessionEdit, LockedPiecesSurviveARegeneration) {
  Session s;
  s.open(test::bundled_spot(), quick());
  s.update();
  s.select(1);
  s.lock({1, 2});
  const std::vector<std::vector<int>> runs = locked_runs(s.edited().wire);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_THROW(s.lock({99}), OptionError);
  s.set({{"K", 2}});
  s.update();
  ASSERT_FALSE(s.candidates().empty());
  for (const Candidate& c : s.candidates()) {
    const std::vector<int>& v = c.path.vertices;
    std::vector<int> rev(runs[0].rbegin(), runs[0].rend());
    const bool kept = std::search(v.begin(), v.end(), runs[0].begin(), runs[0].end()) != v.end() ||
                      std::search(v.begin(), v.end(), rev.begin(), rev.end()) != v.end();
    EXPECT_TRUE(kept) << "a regenerated wire lost the locked piece";
  }
  s.select(1);
  int locked = 0;
  for (const WirePiece& p : s.edited().wire.pieces) locked += p.locked;
  EXPECT_GE(locked, 1);
}

TEST(SessionEdit, SaveWritesWhatGenerateWritesAndTheEditedCandidate) {
  Session& s = spot_session();
  s.select(1);
  const std::filesystem::path a = test::temp_dir("session_save_a");
  s.save(a);
  for (const char* f : {"candidates.json", "params.json", "overview.svg", "timings.json",
                        "candidate_01.obj", "candidate_01.svg"})
    EXPECT_TRUE(std::filesystem::exists(a / f)) << f;
  EXPECT_FALSE(std::filesystem::exists(a / "candidate_edited.obj")) << "nothing edited yet";
  s.move_start(0.1);
  const std::filesystem::path b = test::temp_dir("session_save_b");
  s.save(b);
  EXPECT_TRUE(std::filesystem::exists(b / "candidate_edited.obj"));
  const CandidateWire edited = read_candidate(b / "candidates.json", 0, true);
  EXPECT_TRUE(edited.edited);
  EXPECT_EQ(edited.rank, 1);
  EXPECT_EQ(edited.spline.control_points, s.edited().candidate.fit.spline.control_points);
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
}

// A vertex of the surface 3 to 6 l̄ away from the edited wire, near a point a share `at` along it.
int vertex_beside_the_wire(const Session& s, double at) {
  const TriMesh& mesh = s.model().working.mesh;
  const double lbar = s.mean_edge_length();
  const Eigen::MatrixX3d& pts = s.edited().candidate.path_points;
  const Vec3 on = pts.row(static_cast<int>(at * (pts.rows() - 1))).transpose();
  int best = -1;
  double best_d = INFINITY;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double to_point = (mesh.vertex(v) - on).norm();
    if (to_point > 10 * lbar || to_point > best_d) continue;
    const double d = distance_to_points(pts, mesh.vertex(v));
    if (d > 3 * lbar && d < 6 * lbar) best = v, best_d = to_point;
  }
  return best;
}

// Every shared model: drag, add and remove a site, undo and redo, with the invariants of each.
class SessionSharedModel : public ::testing::TestWithParam<const char*> {};

TEST_P(SessionSharedModel, EditsKeepOneClosedWireAndUndoExactly) {
  WS_REQUIRE_SHARED_MODEL(file, GetParam());
  Session s;
  s.open(file, quick());
  s.update();
  s.select(1);
  const nlohmann::json original = candidate_json(s.edited().candidate, 1);
  const EditableWire before = s.edited().wire;
  const int v = vertex_beside_the_wire(s, 0.4);
  ASSERT_GE(v, 0) << "no vertex beside the wire";
  const Vec3 point = s.model().working.mesh.vertex(v);
  s.drag(point);
  expect_closed_surface_wire(s);
  const double lbar = s.mean_edge_length();
  EXPECT_LE(distance_to_points(s.edited().candidate.path_points, point), 0.5 * lbar);
  EXPECT_LE(distance_to_samples(s.edited().candidate.samples, point), 0.5 * lbar);
  int untouched = 0;
  for (const WirePiece& p : s.edited().wire.pieces)
    for (const WirePiece& q : before.pieces) untouched += p.vertices == q.vertices;
  EXPECT_EQ(untouched, before.num_pieces() - 1);
  const nlohmann::json dragged = candidate_json(s.edited().candidate, 1);
  s.undo();
  EXPECT_EQ(candidate_json(s.edited().candidate, 1), original);
  s.redo();
  EXPECT_EQ(candidate_json(s.edited().candidate, 1), dragged);
  const int w = vertex_beside_the_wire(s, 0.8);
  ASSERT_GE(w, 0);
  s.add_site(s.model().working.mesh.vertex(w));
  expect_closed_surface_wire(s);
  s.remove_site(static_cast<int>(s.edited().wire.sites.size()) - 1);
  expect_closed_surface_wire(s);
  s.undo();
  s.undo();
  s.undo();
  EXPECT_EQ(candidate_json(s.edited().candidate, 1), original);
}

INSTANTIATE_TEST_SUITE_P(Models, SessionSharedModel,
                         ::testing::Values("spot_2930v.obj", "spot_low_829v.obj",
                                           "bunny_closed_3301v.obj", "penguin_3362v.obj",
                                           "torus_genus1_2304v.obj", "skull_genus2_5154v.obj",
                                           "cat_7949v.obj", "blub_fish_10786v.obj",
                                           "stanford_bunny_open_35947v.obj",
                                           "nefertiti_49971v.obj"));

}  // namespace
}  // namespace ws
