// The studio's action layer without a window (apps/studio/actions.h): the same calls the buttons
// and `--script` make, on the bundled Spot with quick options; one session shared by the cases
// that only look, fresh ones for those that edit.
#include "actions.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "support/models.h"
#include "wiresculpt/core/error.h"

namespace ws::studio {
namespace {

// Recent files go to a folder of the test's own, never the user's ~/.config (each case may run in
// a process of its own under ctest).
const bool kOwnConfig = [] {
  setenv("XDG_CONFIG_HOME", test::temp_dir("studio-config").c_str(), 1);
  return true;
}();

nlohmann::json quick() { return {{"resolution", 80}, {"M", 4}, {"K", 3}, {"max-sites", 8}}; }

// One studio with Spot generated, for the read-only cases.
Studio& generated() {
  static Studio* s = [] {
    auto* st = new Studio;
    st->run({{"open", test::bundled_spot().string()}}, nullptr);
    st->run({{"set", quick()}}, nullptr);
    st->run({{"generate", nlohmann::json::object()}}, nullptr);
    return st;
  }();
  return *s;
}

// A vertex of the working mesh: a point on the surface.
Vec3 surface_point(const Studio& s, double t) {
  const TriMesh& m = s.session().model().working.mesh;
  return m.vertex(static_cast<int>(t * (m.num_vertices() - 1)));
}

TEST(StudioActions, GenerateChoosesTheBestCandidateAndPublishesIt) {
  Studio& s = generated();
  const nlohmann::json st = s.state_json();
  ASSERT_GE(st["candidates"].size(), 2u);
  EXPECT_EQ(st["selected"], 1);
  EXPECT_TRUE(st["stale"].empty());
  EXPECT_LE(st["candidates"][0]["E"].get<double>(), st["candidates"][1]["E"].get<double>());
  const auto p = s.published();
  ASSERT_TRUE(p->snapshot && p->snapshot->edited && p->snapshot->candidates);
  EXPECT_EQ(p->selected, 1);
  EXPECT_EQ(p->snapshot->candidates->size(), st["candidates"].size());
  EXPECT_EQ(p->params["resolution"], 80);
}

TEST(StudioActions, SelectSwitchesTheShownWire) {
  Studio& s = generated();
  const auto before = s.published()->snapshot->edited;
  s.run({{"select", 2}}, nullptr);
  const auto after = s.published()->snapshot->edited;
  ASSERT_TRUE(after);
  EXPECT_EQ(after->rank, 2);
  EXPECT_NE(before->candidate.metrics.wire_length, after->candidate.metrics.wire_length);
  EXPECT_THROW(s.run({{"select", 99}}, nullptr), OptionError);
  EXPECT_EQ(s.published()->selected, 2) << "a refused select changes nothing";
  s.run({{"select", 1}}, nullptr);
}

TEST(StudioActions, EditsUndoAndRedo) {
  Studio s;
  s.run({{"open", test::bundled_spot().string()}}, nullptr);
  s.set(quick());
  s.generate();
  const double length0 = s.session().edited().candidate.metrics.wire_length;
  const Vec3 p = surface_point(s, 0.37);
  s.run({{"add_site", {p.x(), p.y(), p.z()}}}, nullptr);
  nlohmann::json st = s.state_json();
  ASSERT_EQ(st["edits"].size(), 1u);
  EXPECT_EQ(st["edits"][0]["op"], "add_site");
  EXPECT_TRUE(st["can_undo"].get<bool>());
  EXPECT_NE(st["edited"]["length"].get<double>(), length0) << "the scores follow the edit";
  s.run({{"undo", nullptr}}, nullptr);
  EXPECT_EQ(s.state_json()["edits"].size(), 0u);
  EXPECT_DOUBLE_EQ(s.session().edited().candidate.metrics.wire_length, length0);
  EXPECT_TRUE(s.published()->can_redo);
  s.run({{"redo", nullptr}}, nullptr);
  EXPECT_EQ(s.state_json()["edits"].size(), 1u);
  const Vec3 q = surface_point(s, 0.81);
  s.run({{"drag", {q.x(), q.y(), q.z()}}}, nullptr);
  EXPECT_EQ(s.state_json()["edits"][1]["op"], "drag");
  s.run({{"lock", {0}}}, nullptr);
  s.run({{"move_start", 0.5}}, nullptr);
  s.run({{"smoothness", 20.0}}, nullptr);
  EXPECT_EQ(s.state_json()["edits"].size(), 5u);
  EXPECT_DOUBLE_EQ(s.state_json()["edited"]["smoothness"].get<double>(), 20.0);
  EXPECT_THROW(s.run({{"add_site", {1e6, 1e6, 1e6}}}, nullptr), OptionError)
      << "a point far off the surface is refused";
  EXPECT_EQ(s.state_json()["edits"].size(), 5u);
}

TEST(StudioActions, GenerateFromTheCameraView) {
  Studio s;
  s.run({{"open", test::bundled_spot().string()}}, nullptr);
  s.set(quick());
  s.run({{"view", "right"}}, nullptr);
  s.collect_view();
  s.run({{"view", "30,20"}}, nullptr);
  s.run({{"generate", {{"from_view", true}}}}, nullptr);
  const nlohmann::json views = s.state_json()["views"];
  ASSERT_EQ(views.size(), 2u);
  EXPECT_EQ(views[0], "90,0");
  EXPECT_EQ(views[1], "30,20");
  EXPECT_EQ(s.published()->params["view"], views);
}

TEST(StudioActions, FabricateAndExportWriteFiles) {
  Studio& s = generated();
  const std::filesystem::path dir = test::temp_dir("studio-pack");
  s.run({{"fabrication", {{"size-mm", 120.0}, {"gauge", 16}}}}, nullptr);
  s.run({{"fabricate", (dir / "pack").string()}}, nullptr);
  EXPECT_TRUE(std::filesystem::exists(dir / "pack" / "report.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "pack" / "template.pdf"));
  const auto p = s.published();
  ASSERT_TRUE(p->report.is_object());
  EXPECT_GT(p->report["cut_length_mm"].get<double>(), 0.0);
  for (const char* f : {"w.obj", "w.ma", "w.usda", "w.stl"}) {
    s.run({{"export", (dir / f).string()}}, nullptr);
    EXPECT_GT(std::filesystem::file_size(dir / f), 100u) << f;
  }
  std::ifstream obj(dir / "w.obj");
  const std::string text((std::istreambuf_iterator<char>(obj)), {});
  EXPECT_NE(text.find("cstype bspline"), std::string::npos);
  EXPECT_THROW(s.run({{"export", (dir / "w.xyz").string()}}, nullptr), OptionError);
  EXPECT_THROW(s.run({{"fabrication", {{"size-mm", -3}}}}, nullptr), OptionError);
  EXPECT_EQ(s.published()->fabrication["size-mm"], 120.0) << "a refused option changes nothing";
}

TEST(StudioActions, BadActionsAreRefusedWithReasons) {
  Studio s;
  EXPECT_THROW(s.run({{"fly", 1}}, nullptr), OptionError);
  EXPECT_THROW(s.run(nlohmann::json::array(), nullptr), OptionError);
  EXPECT_THROW(s.run({{"generate", nlohmann::json::object()}}, nullptr), OptionError);
  EXPECT_THROW(s.run({{"screenshot", "x.png"}}, nullptr), OptionError) << "needs the window";
  EXPECT_THROW(s.run({{"orbit", {90, 0}}}, nullptr), OptionError);
  EXPECT_THROW(s.run({{"view", "sideways"}}, nullptr), OptionError);
  EXPECT_THROW(s.run({{"set", {{"a", 99}}}}, nullptr), OptionError);
  try {
    s.run({{"open", "/nonexistent/model.obj"}}, nullptr);
    FAIL() << "a missing model must throw";
  } catch (...) {
    const std::string m = describe_error(std::current_exception());
    EXPECT_EQ(m.rfind("error: /nonexistent/model.obj", 0), 0u) << m;
  }
  EXPECT_FALSE(s.state_json()["open"].get<bool>()) << "a failed open leaves nothing open";
  EXPECT_EQ(script_failure(2, {{"select", 9}}, "error: x"), "action 3 (select): error: x");
}

TEST(StudioActions, ScriptsAreJsonArrays) {
  const std::filesystem::path dir = test::temp_dir("studio-script");
  std::ofstream(dir / "bad.json") << "{\"open\": 1";
  std::ofstream(dir / "obj.json") << "{\"open\": \"a.obj\"}";
  std::ofstream(dir / "ok.json") << "[{\"generate\": {}}]";
  EXPECT_THROW(read_script(dir / "bad.json"), InputError);
  EXPECT_THROW(read_script(dir / "obj.json"), InputError);
  EXPECT_THROW(read_script(dir / "missing.json"), InputError);
  EXPECT_EQ(read_script(dir / "ok.json").size(), 1u);
}

TEST(StudioActions, WorkerRunsJobsInOrderAndCancels) {
  Worker w;
  std::vector<int> order;
  w.submit("one", [&](const Progress&) { order.push_back(1); });
  w.submit("two", [&](const Progress& p) {
    p.report("stage", 0.5);
    order.push_back(2);
  });
  w.submit("fails", [](const Progress&) { throw OptionError("a", "a must be in [0, 2], got 3"); });
  w.wait_idle();
  EXPECT_EQ(order, (std::vector<int>{1, 2}));
  ASSERT_TRUE(w.last_error());
  EXPECT_EQ(*w.last_error(), "error: a must be in [0, 2], got 3");
  const std::vector<std::string> m = w.take_messages();
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0], "fails: error: a must be in [0, 2], got 3");
  // A long job stops at its next check once cancelled.
  std::atomic<bool> started{false};
  w.submit("long", [&](const Progress& p) {
    started = true;
    for (;;) p.check_cancel();
  });
  while (!started) std::this_thread::yield();
  w.cancel();
  w.wait_idle();
  EXPECT_EQ(*w.last_error(), "cancelled");
}

TEST(StudioActions, RecentFilesNewestFirst) {
  setenv("XDG_CONFIG_HOME", test::temp_dir("studio-recent").c_str(), 1);
  add_recent_file("/tmp/a.obj");
  add_recent_file("/tmp/b.obj");
  add_recent_file("/tmp/a.obj");
  const auto r = recent_files();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0], "/tmp/a.obj");
  EXPECT_EQ(r[1], "/tmp/b.obj");
}

}  // namespace
}  // namespace ws::studio
