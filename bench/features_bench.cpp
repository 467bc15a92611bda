// Curvature and feature lines per shared model, on its working mesh, plus
// a 40962-vertex icosphere as a fixed size reference. Models come from ../shared/models or
// $WS_MODELS_DIR.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bench_models.h"
#include "wiresculpt/features/curvature.h"
#include "wiresculpt/features/feature_lines.h"
#include "wiresculpt/features/view.h"
#include "wiresculpt/geometry/heat_geodesics.h"
#include "wiresculpt/landmarks/landmarks.h"
#include "wiresculpt/mesh/io.h"
#include "wiresculpt/mesh/repair.h"
#include "wiresculpt/mesh/shapes.h"
#include "wiresculpt/mesh/working_mesh.h"

namespace {

using ws::bench::model_files;

// The working mesh is built once per model, outside the timed loops.
std::shared_ptr<const ws::TriMesh> working_mesh(const std::filesystem::path& file) {
  const ws::RepairResult rep = ws::repair_mesh(ws::read_mesh(file).mesh, file.string());
  return std::make_shared<const ws::TriMesh>(ws::make_working_mesh(rep.mesh).mesh);
}

void BM_Curvature(benchmark::State& state, std::shared_ptr<const ws::TriMesh> mesh) {
  for (auto _ : state) {
    ws::Curvature c = ws::compute_curvature(*mesh);
    benchmark::DoNotOptimize(c.k1.data());
  }
  state.counters["vertices"] = mesh->num_vertices();
}

void BM_Lines(benchmark::State& state, std::shared_ptr<const ws::TriMesh> mesh, bool all) {
  const ws::Curvature c = ws::compute_curvature(*mesh);
  const std::vector<ws::View> views{ws::make_view(ws::parse_view("front"), mesh->V)};
  ws::FeatureOptions o;
  if (all) o.families = ws::parse_feature_families("contours,suggestive,ridges,valleys,apparent");
  for (auto _ : state) {
    ws::FeatureLines lines = ws::compute_feature_lines(*mesh, c, views, o);
    benchmark::DoNotOptimize(lines.lines.data());
  }
  state.counters["vertices"] = mesh->num_vertices();
}

// The whole stage as the pipeline runs it: curvature, then every family from the front.
void BM_Stage(benchmark::State& state, std::shared_ptr<const ws::TriMesh> mesh) {
  const std::vector<ws::View> views{ws::make_view(ws::parse_view("front"), mesh->V)};
  ws::FeatureOptions o;
  o.families = ws::parse_feature_families("contours,suggestive,ridges,valleys,apparent");
  for (auto _ : state) {
    const ws::Curvature c = ws::compute_curvature(*mesh);
    ws::FeatureLines lines = ws::compute_feature_lines(*mesh, c, views, o);
    benchmark::DoNotOptimize(lines.lines.data());
  }
  state.counters["vertices"] = mesh->num_vertices();
}

// Landmark detection with the heat factorization shared, as the pipeline runs it.
void BM_Landmarks(benchmark::State& state, std::shared_ptr<const ws::TriMesh> mesh) {
  const ws::HeatGeodesics heat(*mesh);
  for (auto _ : state) {
    ws::LandmarkSet sites = ws::detect_landmarks(*mesh, {}, {}, &heat);
    benchmark::DoNotOptimize(sites.sites.data());
    state.counters["sites"] = static_cast<double>(sites.sites.size());
  }
  state.counters["vertices"] = mesh->num_vertices();
}

// The distance to the default feature lines (one polyline-source heat query).
void BM_FeatureDistance(benchmark::State& state, std::shared_ptr<const ws::TriMesh> mesh) {
  const ws::HeatGeodesics heat(*mesh);
  const ws::Curvature c = ws::compute_curvature(*mesh);
  const std::vector<ws::View> views{ws::make_view(ws::parse_view("front"), mesh->V)};
  const ws::FeatureLines lines = ws::compute_feature_lines(*mesh, c, views, {});
  std::vector<ws::SurfacePolyline> polylines;
  for (const auto& l : lines.lines) polylines.push_back(l.points);
  if (polylines.empty()) {
    state.SkipWithError("no feature lines");
    return;
  }
  for (auto _ : state) {
    Eigen::VectorXd d = heat.distance_to_polylines(polylines);
    benchmark::DoNotOptimize(d.data());
  }
  state.counters["vertices"] = mesh->num_vertices();
}

void register_mesh(const std::string& name, std::shared_ptr<const ws::TriMesh> mesh) {
  benchmark::RegisterBenchmark(("curvature/" + name).c_str(), BM_Curvature, mesh)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("lines_default/" + name).c_str(), BM_Lines, mesh, false)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("lines_all/" + name).c_str(), BM_Lines, mesh, true)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("landmarks/" + name).c_str(), BM_Landmarks, mesh)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("feature_distance/" + name).c_str(), BM_FeatureDistance, mesh)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("stage_all/" + name).c_str(), BM_Stage, mesh)
      ->Unit(benchmark::kMillisecond);
}

const bool registered = [] {
  register_mesh("icosphere_40962v", std::make_shared<const ws::TriMesh>(ws::shapes::icosphere(6)));
  for (const auto& f : model_files()) register_mesh(f.stem().string(), working_mesh(f));
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
