// wiresculpt generate MODEL -o DIR: ranked candidate wires (docs/method.md §3-8), with their
// curves, pictures and a gallery. A thin layer over the library's session: the options come from
// the parameter table, the files are the session's `save`.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "cli_fabricate.h"
#include "cli_generate.h"
#include "cli_params.h"
#include "commands.h"
#include "wiresculpt/core/error.h"
#include "wiresculpt/pipeline/session.h"

namespace ws::cli {

void add_generate_options(CLI::App& cmd, TableOptions& options) {
  options.add(cmd, generate_param_infos(), [](const ParamInfo&) { return true; });
}

namespace {

struct GenerateArgs {
  std::filesystem::path model;
  std::filesystem::path out_dir;
  std::filesystem::path params;
  TableOptions options;
  int threads = 0;
  bool fabricate = false;
  TableOptions fabrication;
  CommonOptions common;
};

void print_table(const Session& session, const std::filesystem::path& dir) {
  std::printf("%4s  %7s  %7s  %7s  %10s  %8s  %10s  %9s  %s\n", "rank", "E", "Ec", "Er", "length",
              "coverage", "redundancy", "min bend", "sites");
  const std::vector<Candidate>& cands = session.candidates();
  for (std::size_t i = 0; i < cands.size(); ++i) {
    const Candidate& c = cands[i];
    const CandidateMetrics& m = c.metrics;
    std::printf("%4zu  %7.4f  %7.4f  %7.4f  %10.4g  %7.1f%%  %9.1f%%  %7.2f l  %d/%d\n", i + 1,
                c.energy.E, c.energy.Ec, c.energy.Er, m.wire_length, 100.0 * m.feature_coverage,
                100.0 * m.redundancy, m.min_bend_radius, m.sites_visited, m.sites_total);
  }
  std::printf("(l = mean edge length of the working mesh, %.4g model units)\n",
              session.mean_edge_length());
  const std::vector<ViewDirection>& asked = session.params().generate.features.views;
  const std::vector<ViewDirection> views = session.resolved_views();
  for (std::size_t v = 0; v < views.size(); ++v) {
    const bool chosen = v < asked.size() && asked[v].automatic;
    std::printf("view %zu: %s (azimuth %.0f, elevation %.0f)%s\n", v + 1, views[v].name.c_str(),
                views[v].azimuth_deg, views[v].elevation_deg,
                chosen ? ", chosen by --view auto; params.json keeps it" : "");
  }
  std::printf(
      "wrote %s: candidates.json, candidate_NN.obj/.svg, overview.svg, params.json, "
      "timings.json\nlook at %s\n",
      dir.string().c_str(), (dir / "overview.svg").string().c_str());
}

int run(GenerateArgs& args) {
  // The folder need not exist yet; the outputs must not replace the model.
  for (const char* name : {"candidates.json", "params.json", "overview.svg", "timings.json"}) {
    std::error_code ec;
    if (std::filesystem::exists(args.out_dir / name, ec) &&
        std::filesystem::equivalent(args.out_dir / name, args.model, ec))
      throw OptionError("refusing to overwrite the input model " + args.model.string());
  }
  const GenerateParams params = generate_params_from(args.options, args.params);
  FabricationParams fabrication;
  if (args.fabricate) fabrication = fabrication_params_from(args.fabrication, {});
  ProgressDisplay display(args.common);
  Session s;
  s.open(args.model, params);
  s.set_threads(args.threads);
  s.update(display.progress());
  s.save(args.out_dir, display.progress());
  display.finish();
  if (!args.common.quiet) print_table(s, args.out_dir);
  if (!args.fabricate) return 0;
  for (std::size_t i = 0; i < s.candidates().size(); ++i) {
    const int rank = static_cast<int>(i) + 1;
    const std::filesystem::path pack =
        args.out_dir / ((rank < 10 ? "fabricate_0" : "fabricate_") + std::to_string(rank));
    const nlohmann::json r = s.fabricate(pack, fabrication, rank, display.progress());
    display.finish();
    if (!args.common.quiet)
      std::printf("candidate %d: cut %.0f mm, %d bends, %zu tight spots, %zu contacts -> %s\n",
                  rank, r["cut_length_mm"].get<double>(), r["bends"]["count"].get<int>(),
                  r["tight_spots"].size(), r["contacts"].size(), pack.string().c_str());
  }
  return 0;
}

}  // namespace

Command register_generate(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "generate", "Ranked candidate wires for a model, with curves, pictures and a gallery");
  cmd->add_option("MODEL", args->model, "Model file (.obj .ply .stl .off .gltf .glb)")->required();
  cmd->add_option("-o,--output", args->out_dir,
                  "Folder to write candidates.json, candidate_NN.obj/.svg, overview.svg into")
      ->required();
  cmd->add_option("--params", args->params,
                  "JSON file of option values (keys: the params keys, the long option names "
                  "without dashes); options on the command line win");
  add_generate_options(*cmd, args->options);
  cmd->add_option("--threads", args->threads, "Worker threads (0: all cores); output is the same")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  cmd->add_flag("--fabricate", args->fabricate,
                "Also write a fabrication pack (as `wiresculpt fabricate`) for every candidate, "
                "into DIR/fabricate_NN, with the fabrication options below");
  add_fabricate_options(*cmd, args->fabrication);
  add_common_options(*cmd, args->common);
  return [args] { return run(*args); };
}

}  // namespace ws::cli
