#include "wiresculpt/pipeline/model.h"

#include <cmath>
#include <limits>
#include <string>

#include "wiresculpt/core/error.h"
#include "wiresculpt/mesh/closest_point.h"

namespace ws {

namespace {

// Barycentric coordinates that put a surface point exactly on corner k of face f.
SurfacePoint corner_point(const TriMesh& mesh, int vertex, const std::vector<int>& a_face_of) {
  const int f = a_face_of[vertex];
  SurfacePoint p{f, Vec3::Zero()};
  for (int k = 0; k < 3; ++k)
    if (mesh.F(f, k) == vertex) p.bary[k] = 1.0;
  return p;
}

}  // namespace

namespace {

// Repair, working mesh and the input -> working map of a model whose input is read.
void build_model(Model& model, const ModelOptions& options, const Progress& progress) {
  const std::string name = model.file.string();
  model.input_vertices = model.input.mesh.num_vertices();
  model.input_triangles = model.input.mesh.num_faces();
  progress.report("repair", 0.0);
  model.repaired = repair_mesh(model.input.mesh, name, options.repair, progress);
  progress.report("repair", 1.0);
  progress.check_cancel();

  model.working = make_working_mesh(model.repaired.mesh, options.working, progress);
  progress.check_cancel();
  const int n_input = model.input.mesh.num_vertices();
  model.input_on_working.assign(n_input, std::nullopt);
  if (!model.working.remeshed) {
    const TriMesh& mesh = model.working.mesh;
    std::vector<int> a_face_of(mesh.num_vertices(), -1);
    for (int f = 0; f < mesh.num_faces(); ++f)
      for (int k = 0; k < 3; ++k) a_face_of[mesh.F(f, k)] = f;
    for (int v = 0; v < n_input; ++v) {
      const int r = model.repaired.input_to_repaired[v];
      if (r >= 0 && a_face_of[r] >= 0) model.input_on_working[v] = corner_point(mesh, r, a_face_of);
    }
  } else if (options.map_input_vertices) {
    progress.report("transfer", 0.0);
    const ClosestPointQuery query(model.working.mesh);
    for (int v = 0; v < n_input; ++v) {
      if (model.repaired.input_to_repaired[v] < 0) continue;
      model.input_on_working[v] = query.closest(model.input.mesh.vertex(v));
      if (v % 4096 == 0) {
        progress.report("transfer", static_cast<double>(v) / n_input);
        progress.check_cancel();
      }
    }
    progress.report("transfer", 1.0);
  } else {
    model.input_on_working.clear();  // not mapped: transfer_to_input refuses
  }
  if (!options.keep_input_meshes) {
    model.input.mesh = TriMesh();
    model.repaired.mesh = TriMesh();
    model.repaired.input_to_repaired = {};
  }
}

void check_mesh(const TriMesh& mesh, const std::string& name, const ReadOptions& options) {
  if (mesh.num_faces() == 0) throw InputError(name, "the mesh has no triangles");
  if (static_cast<std::size_t>(mesh.num_faces()) > options.max_faces)
    throw InputError(name, "the mesh has " + std::to_string(mesh.num_faces()) +
                               " triangles, more than max-faces (" +
                               std::to_string(options.max_faces) + ")");
  if (!mesh.V.allFinite()) throw InputError(name, "a vertex coordinate is not finite");
  if (mesh.F.size() > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.num_vertices()))
    throw InputError(name,
                     "a triangle refers to a vertex that does not exist (indices must be "
                     "0 to " +
                         std::to_string(mesh.num_vertices() - 1) + ")");
}

}  // namespace

Model load_model(const std::filesystem::path& file, const ModelOptions& options,
                 const Progress& progress) {
  Model model;
  model.file = file;
  progress.report("read", 0.0);
  model.input = read_mesh(file, options.read, progress);
  progress.report("read", 1.0);
  progress.check_cancel();
  build_model(model, options, progress);
  return model;
}

Model load_model(const TriMesh& mesh, const std::string& name, const ModelOptions& options,
                 const Progress& progress) {
  check_mesh(mesh, name, options.read);
  Model model;
  model.file = name;
  model.input.mesh = mesh;
  model.input.polygons_read = static_cast<std::size_t>(mesh.num_faces());
  build_model(model, options, progress);
  return model;
}

Eigen::MatrixXd transfer_to_input(const Model& model, const Eigen::MatrixXd& values) {
  const TriMesh& mesh = model.working.mesh;
  const int n = model.num_input_vertices();
  if (static_cast<int>(model.input_on_working.size()) != n)
    throw Error("transfer_to_input: the model was loaded without map_input_vertices");
  Eigen::MatrixXd out(n, values.cols());
  for (int v = 0; v < n; ++v) {
    const auto& p = model.input_on_working[v];
    if (!p) {
      out.row(v).setConstant(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    out.row(v) = p->bary[0] * values.row(mesh.F(p->face, 0)) +
                 p->bary[1] * values.row(mesh.F(p->face, 1)) +
                 p->bary[2] * values.row(mesh.F(p->face, 2));
  }
  return out;
}

SurfacePoint working_point_of_input_vertex(const Model& model, long input_vertex) {
  if (input_vertex < 0 || input_vertex >= model.num_input_vertices())
    throw OptionError(
        "vertex " + std::to_string(input_vertex) + " is out of range: " + model.file.string() +
        " has " + std::to_string(model.num_input_vertices()) + " vertices (0-based indices 0.." +
        std::to_string(model.num_input_vertices() - 1) + ")");
  if (static_cast<long>(model.input_on_working.size()) != model.num_input_vertices())
    throw Error("working_point_of_input_vertex: the model was loaded without map_input_vertices");
  const auto& p = model.input_on_working[input_vertex];
  if (!p)
    throw OptionError("vertex " + std::to_string(input_vertex) + " of " + model.file.string() +
                      " was removed by repair (unreferenced or in a dropped component)");
  return *p;
}

}  // namespace ws
