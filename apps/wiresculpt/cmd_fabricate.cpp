// wiresculpt fabricate DIR --candidate N -o PACK: a chosen candidate at real size, with what is
// needed to make it (docs/method.md §10): curve files for Maya, Blender and USD, a tube mesh, the
// length to cut, the bend list, tight spots, contacts and 1:1 printable templates. With --curve, a
// wire edited outside WireSculpt (OBJ, USD, Maya ASCII or a JSON list of points) instead.
#include <charconv>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "cli_fabricate.h"
#include "cli_params.h"
#include "commands.h"
#include "wiresculpt/core/error.h"
#include "wiresculpt/export/curve_readers.h"
#include "wiresculpt/mesh/io.h"
#include "wiresculpt/pipeline/documents.h"
#include "wiresculpt/pipeline/fabrication_pack.h"

namespace ws::cli {

void add_fabricate_options(CLI::App& cmd, TableOptions& options) {
  options.add(cmd, fabrication_param_infos(), [](const ParamInfo&) { return true; });
}

namespace {

struct FabricateArgs {
  std::filesystem::path dir;
  std::string candidate = "1";
  std::filesystem::path curve;
  std::string curve_units = "model";
  std::filesystem::path model;
  std::filesystem::path pack;
  std::filesystem::path params;
  TableOptions options;
  TableOptions frame;  // up and view, for a curve (a candidates file records its own)
  CommonOptions common;
};

void print_summary(const nlohmann::json& r, const std::filesystem::path& pack) {
  std::printf("wire %.1f mm + allowance %.1f mm: cut %.1f mm of %.3g mm wire\n",
              r["wire_length_mm"].get<double>(), r["allowance_mm"].get<double>(),
              r["cut_length_mm"].get<double>(), r["wire"]["diameter_mm"].get<double>());
  std::printf("%d bends (feeds within %.2f mm of the curve), %zu tight spots, %zu contacts\n",
              r["bends"]["count"].get<int>(), r["bends"]["max_deviation_mm"].get<double>(),
              r["tight_spots"].size(), r["contacts"].size());
  std::printf(
      "wrote %s: report.md, steps.md, bends.csv, template.pdf, template_*.svg, wire.obj/"
      ".ma/.usda/.svg, tube.stl/.obj/.ply\nstart with %s\n",
      pack.string().c_str(), (pack / "report.md").string().c_str());
  if (r.contains("jig") && r["jig"].value("made", false)) {
    const nlohmann::json& j = r["jig"];
    // "file" is null when the jig is split into parts that fit the bed.
    const std::string file = j.contains("file") && j["file"].is_string()
                                 ? j["file"].get<std::string>()
                                 : std::string("jig_part_*.stl");
    std::printf("jig: %s, %zu clips, %d part(s), longest unsupported stretch %.0f mm\n",
                file.c_str(), j["supports"].size(), j.value("parts", 1),
                j.value("largest_unsupported_span_mm", 0.0));
  }
}

// "3" or "edited".
int parse_candidate(const std::string& text, bool* edited) {
  *edited = text == "edited";
  if (*edited) return 0;
  int rank = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), rank);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size() || rank < 1)
    throw OptionError("--candidate must be a rank (1, 2, ...) or 'edited', got '" + text + "'");
  return rank;
}

nlohmann::json fabricate_candidate(const FabricateArgs& args, const FabricationParams& params,
                                   const Progress& progress) {
  bool edited = false;
  const int rank = parse_candidate(args.candidate, &edited);
  const std::filesystem::path file = args.dir / "candidates.json";
  const CandidateWire c = read_candidate(file, rank, edited);
  WireSource source;
  source.label = (edited ? "edited candidate " : "candidate ") + std::to_string(c.rank);
  source.file = file.string();
  source.rank = c.rank;
  source.edited = edited;
  source.model_file = c.model_file;
  return write_fabrication_pack(c.spline, params, source, WireFrame{c.up, c.view}, args.pack,
                                progress);
}

// A wire edited outside WireSculpt: the curve file at its units, scaled by the model when given.
nlohmann::json fabricate_curve(const FabricateArgs& args, const FabricationParams& params,
                               const Progress& progress) {
  const CurveFile curve = read_curve_file(args.curve);
  const GenerateParams frame_params = generate_params_from(args.frame, {});
  WireFrame frame;
  frame.up = frame_params.generate.features.camera.up;
  frame.view = frame_params.generate.features.views.front();
  const Vec3 up = frame.up == UpAxis::kZ ? Vec3::UnitZ() : Vec3::UnitY();
  std::optional<double> mm_per_unit;
  if (args.curve_units == "mm") {
    if (params.size_mm || params.height_mm)
      throw OptionError(
          "--size-mm and --height-mm do not go with --curve-units mm (the curve is at "
          "its real size)");
    mm_per_unit = curve.units_mm.value_or(1.0);
  } else if (!args.model.empty()) {
    const ReadResult model = read_mesh(args.model);
    mm_per_unit = model_scale_mm(bounding_box(model.mesh.V), params, up);
  }
  WireSource source;
  source.label = "curve " + args.curve.filename().string();
  source.file = args.curve.string();
  source.model_file = args.model.string();
  source.edited = true;
  FabricationParams p = params;
  if (mm_per_unit) p.size_mm.reset(), p.height_mm.reset();  // the scale is fixed
  return write_fabrication_pack(curve.spline, p, source, frame, args.pack, progress, mm_per_unit);
}

}  // namespace

Command register_fabricate(CLI::App& app) {
  auto args = std::make_shared<FabricateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "fabricate", "A candidate at real size: bends, templates, tube and curve files");
  auto* dir = cmd->add_option("DIR", args->dir, "Folder written by `wiresculpt generate`");
  cmd->add_option("-n,--candidate", args->candidate,
                  "Which candidate: its rank (1 = best), or 'edited' for the edited candidate a "
                  "session saved")
      ->capture_default_str();
  auto* curve = cmd->add_option("--curve", args->curve,
                                "A wire edited outside WireSculpt instead of a candidate: an OBJ "
                                "(curv or l), USD .usda BasisCurves, Maya .ma nurbsCurve or a JSON "
                                "list of points");
  curve->excludes(dir);
  cmd->add_option("--curve-units", args->curve_units,
                  "The curve's units: model (scaled to --size-mm/--height-mm: by the model's size "
                  "with --model, else by the wire's own) or mm (already at real size)")
      ->check(CLI::IsMember({"model", "mm"}))
      ->capture_default_str();
  cmd->add_option("--model", args->model,
                  "With --curve in model units: the model it was made on, which sets the scale")
      ->needs(curve);
  args->frame.add(*cmd, generate_param_infos(),
                  [](const ParamInfo& i) { return i.key == "up" || i.key == "view"; });
  cmd->add_option("-o,--output", args->pack, "Folder to write the fabrication pack into")
      ->required();
  cmd->add_option("--params", args->params,
                  "JSON file of fabrication option values (params keys); the command line wins");
  add_fabricate_options(*cmd, args->options);
  add_common_options(*cmd, args->common);
  return [args] {
    const FabricationParams params = fabrication_params_from(args->options, args->params);
    ProgressDisplay display(args->common);
    if (args->dir.empty() && args->curve.empty())
      throw OptionError("give a generate folder DIR, or a curve with --curve");
    const nlohmann::json r = args->curve.empty()
                                 ? fabricate_candidate(*args, params, display.progress())
                                 : fabricate_curve(*args, params, display.progress());
    display.finish();
    if (!args->common.quiet) print_summary(r, args->pack);
    return 0;
  };
}

}  // namespace ws::cli
