// wiresculpt info MODEL [--json]: what the model is, what repair did, what the working mesh is.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "cli_params.h"
#include "commands.h"

namespace ws::cli {

namespace {

struct InfoArgs {
  std::filesystem::path model;
  bool json = false;
  TableOptions model_options;
  CommonOptions common;
};

// Units as far as the format defines them: glTF is metres by specification; the others carry
// no unit (STL files are millimetres by custom, which we do not assume).
const char* units_of(MeshFormat format) {
  return format == MeshFormat::kGltf || format == MeshFormat::kGlb ? "m" : "unspecified";
}

nlohmann::json describe(const Model& m) {
  const MeshTopology topo = mesh_topology(m.repaired.mesh);
  const BoundingBox box = bounding_box(m.repaired.mesh.V);
  nlohmann::json j;
  j["file"] = m.file.string();
  j["format"] = format_name(m.input.format);
  j["units"] = units_of(m.input.format);
  j["input"] = {{"vertices", m.input.mesh.num_vertices()},
                {"triangles", m.input.mesh.num_faces()},
                {"polygons", m.input.polygons_read},
                {"components", m.repaired.components_in_input}};
  j["repaired"] = {{"vertices", m.repaired.mesh.num_vertices()},
                   {"triangles", m.repaired.mesh.num_faces()},
                   {"components", topo.components},
                   {"boundary_loops", topo.boundary_loops},
                   {"euler_characteristic", topo.euler_characteristic},
                   {"genus", topo.genus},
                   {"area", surface_area(m.repaired.mesh)}};
  j["bounding_box"] = {{"min", json_vec(box.min)},
                       {"max", json_vec(box.max)},
                       {"size", json_vec(box.extent())},
                       {"diagonal", box.diagonal()}};
  nlohmann::json repairs = nlohmann::json::array();
  for (const RepairAction& r : m.repaired.repairs)
    repairs.push_back({{"what", r.what}, {"count", r.count}});
  j["repairs"] = repairs;
  j["working"] = {{"vertices", m.working.mesh.num_vertices()},
                  {"triangles", m.working.mesh.num_faces()},
                  {"mean_edge_length", m.working.mean_edge_length},
                  {"target_edge_length", m.working.target_edge_length},
                  {"remeshed", m.working.remeshed},
                  {"noisy", m.working.noisy}};
  j["warnings"] = m.input.warnings;
  return j;
}

void print_text(const nlohmann::json& j) {
  auto num = [](const nlohmann::json& v) { return v.dump(); };
  std::cout << j["file"].get<std::string>() << " (" << j["format"].get<std::string>() << ")\n";
  const auto& in = j["input"];
  std::cout << "  as read:   " << num(in["vertices"]) << " vertices, " << num(in["triangles"])
            << " triangles (" << num(in["polygons"]) << " polygons), " << num(in["components"])
            << " component(s)\n";
  const auto& r = j["repaired"];
  std::cout << "  repaired:  " << num(r["vertices"]) << " vertices, " << num(r["triangles"])
            << " triangles, " << num(r["components"]) << " component(s), "
            << num(r["boundary_loops"]) << " boundary loop(s), genus " << num(r["genus"]) << "\n";
  const auto& b = j["bounding_box"];
  std::printf("  size:      %.6g x %.6g x %.6g (diagonal %.6g, units %s)\n",
              b["size"][0].get<double>(), b["size"][1].get<double>(), b["size"][2].get<double>(),
              b["diagonal"].get<double>(), j["units"].get<std::string>().c_str());
  std::cout << std::flush;
  if (j["repairs"].empty()) {
    std::cout << "  repairs:   none needed\n";
  } else {
    std::cout << "  repairs:\n";
    for (const auto& a : j["repairs"])
      std::cout << "    - " << a["what"].get<std::string>() << ": " << num(a["count"]) << "\n";
  }
  const auto& w = j["working"];
  std::printf("  working:   %lld vertices, %lld triangles, mean edge length %.6g%s\n",
              w["vertices"].get<long long>(), w["triangles"].get<long long>(),
              w["mean_edge_length"].get<double>(),
              w["remeshed"].get<bool>() ? " (remeshed)" : " (not remeshed)");
  if (w["noisy"].get<bool>())
    std::printf(
        "  noisy:     neighbouring faces turn sharply all over; creases were judged at the "
        "working scale\n");
}

}  // namespace

Command register_info(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "info", "Describe a model: counts as read and after repair, topology, size, working mesh");
  cmd->add_option("MODEL", args->model, "Model file (.obj .ply .stl .off .gltf .glb)")->required();
  cmd->add_flag("--json", args->json, "Print the description as JSON");
  add_model_options(*cmd, args->model_options, false);
  add_common_options(*cmd, args->common);
  return [args] {
    ProgressDisplay display(args->common);
    const ModelOptions options = generate_params_from(args->model_options, {}).model;
    const Model model = load_model(args->model, options, display.progress());
    display.finish();
    const nlohmann::json j = describe(model);
    if (args->json) {
      std::cout << j.dump(2) << "\n";
    } else {
      print_text(j);
    }
    return 0;
  };
}

}  // namespace ws::cli
