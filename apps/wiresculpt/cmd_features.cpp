// wiresculpt features MODEL -o DIR: feature lines, landmark sites and attraction weights, with a
// picture of them over the model's silhouette. A thin layer over the library's session, run up
// to the attraction stage.
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "cli_params.h"
#include "commands.h"
#include "wiresculpt/core/error.h"
#include "wiresculpt/export/colormap.h"
#include "wiresculpt/export/drawings.h"
#include "wiresculpt/pipeline/documents.h"
#include "wiresculpt/pipeline/session.h"

namespace ws::cli {

namespace {

struct FeaturesArgs {
  std::filesystem::path model;
  std::filesystem::path out_dir;
  TableOptions options;
  CommonOptions common;
};

bool is_feature_option(const ParamInfo& i) {
  return i.group == "model" || i.group == "features" || i.group == "landmarks" ||
         i.group == "attraction";
}

int run(FeaturesArgs& args) {
  const GenerateParams params = generate_params_from(args.options, {});
  ProgressDisplay display(args.common);
  Session session;
  session.open(args.model, params);
  session.update(display.progress(), Stage::kAttraction);
  const FeatureStage& stage = session.features();
  const TriMesh& mesh = session.model().working.mesh;
  const FeatureStageOptions& o = params.generate.features;

  // The options as params keys (the same keys a params file of `generate` takes).
  nlohmann::json options = nlohmann::json::object();
  const nlohmann::json all = to_json(params);
  for (const ParamInfo& i : generate_param_infos())
    if (is_feature_option(i)) options[i.key] = all[i.key];
  const nlohmann::json j =
      features_json(args.model, mesh, session.mean_edge_length(), stage, options);

  // Two panels: the first view and one from the side.
  std::vector<DrawingPanel> panels;
  const ViewDirection front = session.resolved_views().front();
  panels.push_back({stage.views.front(), "view " + front.name});
  const ViewDirection side = side_view_of(front);
  panels.push_back({make_view(side, mesh.V, o.camera), "side (" + side.name + ")"});
  const std::string svg = features_svg(mesh, stage.lines, stage.landmarks, panels);

  const double lo = 1.0 - o.attraction.a / 2.0;
  const Eigen::MatrixX3d colors = colorize(stage.attraction, lo, 1.0);

  const WritingFiles writing;  // a cancel waits until every file is complete
  prepare_output_dir(args.out_dir);
  write_file_atomically(args.out_dir / "features.json", j.dump(1) + "\n");
  write_file_atomically(args.out_dir / "features.svg", svg);
  write_ply(args.out_dir / "attraction.ply", mesh, /*binary=*/true, colors);
  display.finish();

  if (!args.common.quiet) {
    std::cout << stage.landmarks.sites.size() << " landmark sites, " << stage.lines.lines.size()
              << " feature lines (";
    bool first = true;
    for (FeatureFamily f : o.features.families) {
      std::cout << (first ? "" : ", ") << stage.lines.count(f) << " " << feature_family_name(f);
      first = false;
    }
    std::cout << ")\nwrote " << (args.out_dir / "features.json").string() << ", features.svg, "
              << "attraction.ply\n";
  }
  return 0;
}

}  // namespace

Command register_features(CLI::App& app) {
  auto args = std::make_shared<FeaturesArgs>();
  CLI::App* cmd = app.add_subcommand(
      "features", "Feature lines, landmark sites and attraction weights, with pictures");
  cmd->add_option("MODEL", args->model, "Model file (.obj .ply .stl .off .gltf .glb)")->required();
  cmd->add_option("-o,--output", args->out_dir,
                  "Folder to write features.json, features.svg and attraction.ply into")
      ->required();
  args->options.add(*cmd, generate_param_infos(), is_feature_option);
  add_common_options(*cmd, args->common);
  return [args] { return run(*args); };
}

}  // namespace ws::cli
