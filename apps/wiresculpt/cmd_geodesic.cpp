// wiresculpt geodesic MODEL --source V [...] [--each]: heat-method geodesic distances from input
// vertices, reported per input vertex as CSV, optionally as a colour-coded PLY.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <iostream>
#include <memory>
#include <thread>

#include "cli_common.h"
#include "cli_params.h"
#include "commands.h"
#include "wiresculpt/core/error.h"
#include "wiresculpt/core/parallel.h"
#include "wiresculpt/export/colormap.h"
#include "wiresculpt/geometry/heat_geodesics.h"

namespace ws::cli {

namespace {

struct GeodesicArgs {
  std::filesystem::path model;
  std::vector<long> sources;
  bool each = false;
  std::filesystem::path csv;
  std::filesystem::path ply;
  int threads = 0;
  std::string solver = "auto";
  TableOptions model_options;  // and the time factor
  CommonOptions common;
};

// Fixed-point with `decimals` digits after the point, formatted with integer arithmetic (far
// faster than printf-style formatting of millions of cells). v >= 0.
void append_fixed(std::string& out, double v, int decimals, long long scale) {
  const long long n = std::llround(v * static_cast<double>(scale));
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, n / scale);
  out.append(buf, r.ptr);
  if (decimals == 0) return;
  out += '.';
  long long frac = n % scale;
  char digits[24];
  for (int i = decimals - 1; i >= 0; --i) {
    digits[i] = static_cast<char>('0' + frac % 10);
    frac /= 10;
  }
  out.append(digits, decimals);
}

// Header "vertex,d" (nearest source) or "vertex,d<V>..." (one column per source), then one row
// per input vertex in file order; empty cells where repair removed the vertex.
std::string make_csv(const Eigen::MatrixXd& d, const std::vector<long>& sources, bool each,
                     int threads) {
  std::string out = "vertex";
  if (each) {
    for (long s : sources) out += ",d" + std::to_string(s);
  } else {
    out += ",d";
  }
  out += '\n';
  // Rows are formatted in blocks on several threads (for 100 fields on 50k vertices the text is
  // 5M numbers, as long to format as the fields are to compute), then joined in order.
  // Seven significant digits relative to the largest distance: the cells share one absolute
  // precision (max * 1e-7, far below the method's accuracy) and one fixed-point format.
  double max_d = 0.0;
  for (Eigen::Index i = 0; i < d.size(); ++i)
    if (std::isfinite(d.data()[i])) max_d = std::max(max_d, d.data()[i]);
  const int int_digits = max_d >= 1.0 ? static_cast<int>(std::floor(std::log10(max_d))) + 1 : 1;
  const int decimals = std::clamp(
      7 - int_digits +
          (max_d < 1.0 && max_d > 0.0 ? -static_cast<int>(std::floor(std::log10(max_d))) : 0),
      0, 15);
  long long scale = 1;
  for (int i = 0; i < decimals; ++i) scale *= 10;
  const Eigen::Index rows = d.rows();
  const int blocks =
      static_cast<int>(std::min<Eigen::Index>(64, std::max<Eigen::Index>(1, rows / 1024)));
  std::vector<std::string> parts(blocks);
  parallel_for(blocks, threads, [&](int b) {
    const Eigen::Index lo = rows * b / blocks, hi = rows * (b + 1) / blocks;
    std::string& part = parts[b];
    part.reserve(static_cast<std::size_t>(hi - lo) * (8 + 12 * d.cols()));
    char buf[32];
    for (Eigen::Index v = lo; v < hi; ++v) {
      const auto r = std::to_chars(buf, buf + sizeof buf, static_cast<long>(v));
      part.append(buf, r.ptr);
      for (Eigen::Index c = 0; c < d.cols(); ++c) {
        part += ',';
        if (std::isfinite(d(v, c))) append_fixed(part, d(v, c), decimals, scale);
      }
      part += '\n';
    }
  });
  std::size_t total = out.size();
  for (const auto& p : parts) total += p.size();
  out.reserve(total);
  for (const auto& p : parts) out += p;
  return out;
}

// auto: for a batch of fields (--each with 8 or more sources) the per-field cost is the same
// sweep solve for both backends and Eigen's set-up is faster; for one or a few fields CHOLMOD's
// supernodal solve is faster (docs/BENCHMARKS.md).
SolverBackend choose_backend(const GeodesicArgs& args) {
  if (args.solver == "eigen") return SolverBackend::kEigenLDLT;
  if (args.solver == "cholmod") {
    if (!solver_backend_available(SolverBackend::kCholmod))
      throw OptionError("--solver cholmod: this build has no CHOLMOD (WS_USE_CHOLMOD=OFF)");
    return SolverBackend::kCholmod;
  }
  if (args.each && args.sources.size() >= 8) return SolverBackend::kEigenLDLT;
  return default_solver_backend();
}

int run(const GeodesicArgs& args) {
  if (!args.csv.empty()) check_output_path(args.csv, args.model);
  if (!args.ply.empty()) check_output_path(args.ply, args.model);
  ProgressDisplay display(args.common);
  const Progress& progress = display.progress();
  const GenerateParams params = generate_params_from(args.model_options, {});
  const Model model = load_model(args.model, params.model, progress);

  std::vector<SurfacePoint> points;
  points.reserve(args.sources.size());
  for (long s : args.sources) points.push_back(working_point_of_input_vertex(model, s));

  progress.report("factor", 0.0);
  HeatOptions heat = params.heat_options();
  heat.backend = choose_backend(args);
  const HeatGeodesics solver(model.working.mesh, heat);
  progress.report("factor", 1.0);
  progress.check_cancel();

  Eigen::MatrixXd on_working;
  if (args.each) {
    on_working = solver.distance_each(points, args.threads, progress);
  } else {
    on_working = solver.distance(points);
  }
  progress.check_cancel();
  const Eigen::MatrixXd d = transfer_to_input(model, on_working);

  if (!args.csv.empty()) {
    progress.report("write", 0.0);
    const std::string csv = make_csv(d, args.sources, args.each, args.threads);
    progress.check_cancel();
    const WritingFiles writing;
    write_file_atomically(args.csv, csv);
  }
  if (!args.ply.empty()) {
    const Eigen::VectorXd first = d.col(0);
    double hi = 0.0;
    for (Eigen::Index i = 0; i < first.size(); ++i)
      if (std::isfinite(first[i])) hi = std::max(hi, first[i]);
    // Vertex colours only: isolines drawn per vertex come out as blotches on coarse inputs.
    const Eigen::MatrixX3d colors = colorize(first, 0.0, hi);
    const WritingFiles writing;
    write_ply(args.ply, model.input.mesh, /*binary=*/true, colors);
  }
  display.finish();

  if (args.csv.empty()) {
    std::cout << make_csv(d, args.sources, args.each, args.threads);
  } else if (!args.common.quiet) {
    std::cerr << "wrote " << args.csv.string() << " (" << d.rows() << " vertices, " << d.cols()
              << (args.each ? " fields)\n" : " field)\n");
  }
  if (!args.ply.empty() && !args.common.quiet)
    std::cerr << "wrote " << args.ply.string() << " (coloured by distance"
              << (args.each ? " to the first source" : "") << ")\n";
  return 0;
}

}  // namespace

Command register_geodesic(CLI::App& app) {
  auto args = std::make_shared<GeodesicArgs>();
  CLI::App* cmd = app.add_subcommand(
      "geodesic",
      "Geodesic distances (heat method) from source vertices, one row per input vertex");
  cmd->add_option("MODEL", args->model, "Model file (.obj .ply .stl .off .gltf .glb)")->required();
  cmd->add_option("-s,--source", args->sources,
                  "Source vertex: 0-based index into the input file's vertices (repeatable)")
      ->required()
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--each", args->each,
                "One distance column per source (d<V>) instead of the distance to the nearest");
  cmd->add_option("-o,--output", args->csv, "CSV file to write (default: print to stdout)");
  cmd->add_option("--ply", args->ply, "Also write the model coloured by distance as a PLY file");
  cmd->add_option("-j,--threads", args->threads,
                  "Threads for --each and for writing the CSV (0: all cores)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  cmd->add_option("--solver", args->solver,
                  "Sparse solver: auto (Eigen LDLT for --each with 8+ sources, else the build's "
                  "default, CHOLMOD), cholmod, eigen")
      ->check(CLI::IsMember({"auto", "cholmod", "eigen"}))
      ->capture_default_str();
  add_model_options(*cmd, args->model_options, true);
  add_common_options(*cmd, args->common);
  return [args] { return run(*args); };
}

}  // namespace ws::cli
