// The documents of a run, read and written by the library for every front end:
// - candidates.json (schema wiresculpt.candidates/1), which `generate` and a session's `save`
//   write: the model, the parameters, the views, the landmark sites and the ranked candidate
//   wires, each with its path, spline and metrics, and, after edits, the edited candidate with its
//   list of edits (docs/generate.md documents every field);
// - features.json (schema wiresculpt.features/2): feature lines and landmark sites;
// - the other files of a generate folder (params.json, candidate_NN.obj / .svg, overview.svg).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "wiresculpt/core/progress.h"
#include "wiresculpt/curve/bspline.h"
#include "wiresculpt/features/view.h"
#include "wiresculpt/pipeline/generate.h"

namespace ws {

// One wire of a candidates file, with what fabrication needs to know about it.
struct CandidateWire {
  ClosedBSpline spline;  // in the model's units
  int rank = 0;          // 1-based; the edited candidate keeps the rank it was made from
  bool edited = false;
  std::string model_file;  // as recorded
  UpAxis up = UpAxis::kY;
  ViewDirection view;  // the first view it was designed from
};

// Reads candidate `rank` (1 = best) of a candidates file; `edited` reads the edited candidate
// instead. Throws InputError naming the file for a missing or malformed file, OptionError
// ("candidate" key) for a rank that is not in the file or an edited candidate that is not there.
CandidateWire read_candidate(const std::filesystem::path& candidates_json, int rank,
                             bool edited = false);

// features.json: the model, the options (params keys), the working mesh's size, the landmark
// sites and the feature lines with their points and strengths.
nlohmann::json features_json(const std::filesystem::path& model_file, const TriMesh& working,
                             double mean_edge_length, const FeatureStage& features,
                             const nlohmann::json& options);

// One candidate as candidates.json holds it: rank, E, Ec, Er, closed, site_order, path, spline
// (degree, periodic, control_points, knots, samples) and metrics.
nlohmann::json candidate_json(const Candidate& c, int rank);

// The edited candidate of a session, for candidates.json's "edited" entry.
struct EditedRecord {
  const Candidate* candidate = nullptr;
  int rank = 0;           // the candidate it was made from
  nlohmann::json edits;   // [{"op": ..., ...args}]
  nlohmann::json sites;   // the edited wire's sites
  nlohmann::json pieces;  // its pieces, from the start
};

// What a generation records: the model, the options, the results.
struct GenerateRecord {
  std::filesystem::path model_file;
  long input_vertices = 0, input_triangles = 0;
  const TriMesh* working = nullptr;
  double mean_edge_length = 0.0;
  nlohmann::json parameters;         // to_json(GenerateParams)
  std::vector<ViewDirection> views;  // as used (resolved)
  CameraOptions camera;
  const LandmarkSet* landmarks = nullptr;
  const std::vector<Candidate>* candidates = nullptr;
  int complete_wires = 0;
  const EditedRecord* edited = nullptr;
};

// Every file `generate` writes but timings.json, made in memory, as (name, content):
// candidates.json, params.json, overview.svg, candidate_NN.obj / .svg (and candidate_edited.obj
// / .svg with an edited candidate). Progress stage "pictures".
std::vector<std::pair<std::string, std::string>> generate_files(const GenerateRecord& record,
                                                                const Progress& progress = {});

// Writes the files into `dir` (made if needed), each atomically, and removes candidate_NN files of
// an earlier run with more candidates (and candidate_edited.* when there is no edited one now).
void write_generate_files(const std::filesystem::path& dir,
                          const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace ws
