// Load + repair + remesh time per shared model, one benchmark per stage so
// their medians can be read separately. Models come from ../shared/models or $WS_MODELS_DIR.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_models.h"
#include "wiresculpt/mesh/io.h"
#include "wiresculpt/mesh/repair.h"
#include "wiresculpt/mesh/working_mesh.h"

namespace {

using ws::bench::model_files;

void BM_Read(benchmark::State& state, std::filesystem::path file) {
  for (auto _ : state) {
    ws::ReadResult r = ws::read_mesh(file);
    benchmark::DoNotOptimize(r.mesh.V.data());
    state.counters["vertices"] = static_cast<double>(r.mesh.num_vertices());
  }
}

void BM_Repair(benchmark::State& state, std::filesystem::path file) {
  const ws::ReadResult r = ws::read_mesh(file);
  for (auto _ : state) {
    ws::RepairResult rep = ws::repair_mesh(r.mesh, file.string());
    benchmark::DoNotOptimize(rep.mesh.V.data());
  }
}

void BM_Remesh(benchmark::State& state, std::filesystem::path file) {
  const ws::RepairResult rep = ws::repair_mesh(ws::read_mesh(file).mesh, file.string());
  for (auto _ : state) {
    ws::WorkingMesh w = ws::make_working_mesh(rep.mesh);
    benchmark::DoNotOptimize(w.mesh.V.data());
    state.counters["working_vertices"] = static_cast<double>(w.mesh.num_vertices());
  }
}

const bool registered = [] {
  for (const auto& f : model_files()) {
    const std::string name = f.stem().string();
    benchmark::RegisterBenchmark(("read/" + name).c_str(), BM_Read, f)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("repair/" + name).c_str(), BM_Repair, f)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("remesh/" + name).c_str(), BM_Remesh, f)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
