// The live session's warm paths (pipeline/session.h) on a ~50k-vertex model: a new lambda, a
// drag, adding and removing a site, undo; each measured from a session that has generated once.
// The whole-process figures (`serve` over pipes beside a cold `generate`) are
// scripts/bench_serve.py.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "bench_models.h"
#include "wiresculpt/pipeline/session.h"

namespace {

ws::Session& session() {
  static ws::Session* s = [] {
    auto* session = new ws::Session;
    session->open(ws::bench::models_dir() / "nefertiti_49971v.obj", nlohmann::json::object());
    session->update();
    session->select(1);
    return session;
  }();
  return *s;
}

// A vertex a few mean edge lengths beside the selected wire, a share `at` along it.
ws::Vec3 beside_the_wire(double at) {
  ws::Session& s = session();
  const ws::TriMesh& mesh = s.model().working.mesh;
  const double lbar = s.mean_edge_length();
  const Eigen::MatrixX3d& pts = s.edited().candidate.path_points;
  const ws::Vec3 on = pts.row(static_cast<int>(at * (pts.rows() - 1))).transpose();
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if ((mesh.vertex(v) - on).norm() > 8 * lbar) continue;
    double d = INFINITY;
    for (int i = 0; i < pts.rows(); ++i)
      d = std::min(d, (pts.row(i).transpose() - mesh.vertex(v)).norm());
    if (d > 3 * lbar && d < 6 * lbar) return mesh.vertex(v);
  }
  return on;
}

void BM_SetLambdaAndRerank(benchmark::State& state) {
  ws::Session& s = session();
  double lambda = 1.0;
  for (auto _ : state) {
    lambda = lambda == 1.0 ? 1.5 : 1.0;
    s.set({{"lambda", lambda}});
    s.update();
    benchmark::DoNotOptimize(s.candidates().size());
  }
  s.set({{"lambda", 1.0}});
  s.update();
  s.select(1);
}

void BM_Drag(benchmark::State& state) {
  ws::Session& s = session();
  const ws::Vec3 p = beside_the_wire(0.35);
  for (auto _ : state) {
    s.drag(p);
    state.PauseTiming();
    s.undo();
    state.ResumeTiming();
  }
}

void BM_AddSite(benchmark::State& state) {
  ws::Session& s = session();
  const ws::Vec3 p = beside_the_wire(0.7);
  for (auto _ : state) {
    s.add_site(p);
    state.PauseTiming();
    s.undo();
    state.ResumeTiming();
  }
}

void BM_RemoveSite(benchmark::State& state) {
  ws::Session& s = session();
  const int site = s.edited().candidate.path.site_order.at(2);
  for (auto _ : state) {
    s.remove_site(site);
    state.PauseTiming();
    s.undo();
    state.ResumeTiming();
  }
}

void BM_UndoRedo(benchmark::State& state) {
  ws::Session& s = session();
  s.drag(beside_the_wire(0.35));
  for (auto _ : state) {
    s.undo();
    s.redo();
  }
  s.undo();
}

}  // namespace

BENCHMARK(BM_SetLambdaAndRerank)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK(BM_Drag)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK(BM_AddSite)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK(BM_RemoveSite)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK(BM_UndoRedo)->Unit(benchmark::kMicrosecond)->Iterations(100);
BENCHMARK_MAIN();
