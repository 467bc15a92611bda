// A model as every command sees it: the file as read, the repaired mesh, the working mesh, and
// the correspondence between the input's vertices and the working mesh, so values computed on the
// working mesh can be reported per input vertex (docs/method.md §1).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "wiresculpt/core/progress.h"
#include "wiresculpt/mesh/io.h"
#include "wiresculpt/mesh/repair.h"
#include "wiresculpt/mesh/working_mesh.h"

namespace ws {

struct ModelOptions {
  ReadOptions read;
  RepairOptions repair;
  WorkingMeshOptions working;
  // Locate every input vertex on the working mesh (Model::input_on_working, needed by
  // transfer_to_input). Commands that never map values back to the input's vertices skip it.
  bool map_input_vertices = true;
  // Keep the input and repaired meshes once the working mesh is made (Model::input.mesh,
  // Model::repaired.mesh). A session that needs only the working mesh lets them go, so that
  // nothing of the input's size stays in memory (the counts stay).
  bool keep_input_meshes = true;
};

struct Model {
  std::filesystem::path file;
  ReadResult input;       // as read (its mesh empty when loaded without keep_input_meshes)
  RepairResult repaired;  // repaired, with the input -> repaired vertex map (likewise)
  WorkingMesh working;    // what the method runs on
  // #V_input: where each input vertex lies on the working mesh (face + barycentric), or nullopt
  // where repair removed it. Without remeshing these are the repaired vertices themselves. Empty
  // when the model was remeshed and loaded without map_input_vertices.
  std::vector<std::optional<SurfacePoint>> input_on_working;

  int input_vertices = 0, input_triangles = 0;  // the input's size, kept or not

  int num_input_vertices() const { return input_vertices; }
};

// Reads, repairs and builds the working mesh. Throws InputError for unusable input, OptionError
// for invalid options, Cancelled when progress.cancel is set.
Model load_model(const std::filesystem::path& file, const ModelOptions& options = {},
                 const Progress& progress = {});

// The same for a mesh given in memory (a host application's mesh: Blender's, Maya's), named
// `name` in messages. Its vertices and triangles are checked as a reader checks a file's
// (finite coordinates, indices in range, at least one triangle, at most read.max_faces).
Model load_model(const TriMesh& mesh, const std::string& name, const ModelOptions& options = {},
                 const Progress& progress = {});

// Values on the working mesh's vertices, interpolated at each input vertex; NaN where repair
// removed the input vertex. `values` is #V_working by k; the result is #V_input by k.
Eigen::MatrixXd transfer_to_input(const Model& model, const Eigen::MatrixXd& values);

// The point on the working mesh that stands for input vertex `input_vertex` (0-based, file
// order). Throws OptionError when the index is out of range or repair removed that vertex.
SurfacePoint working_point_of_input_vertex(const Model& model, long input_vertex);

}  // namespace ws
