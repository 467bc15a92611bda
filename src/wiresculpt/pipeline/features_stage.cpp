#include "wiresculpt/pipeline/features_stage.h"

#include <limits>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/format.h"
#include "wiresculpt/features/view_select.h"

namespace ws {

namespace {

// The stage's cameras, one per option view. A view "auto" is chosen for the model from its
// landmark sites (features/view_select.h, default options) and reported; the view made from it
// carries the chosen direction (View::angles), whose name `--view` takes to repeat the run.
std::vector<View> resolve_views(const TriMesh& mesh, const LandmarkSet& landmarks,
                                const FeatureStageOptions& options, const Progress& progress) {
  std::vector<View> views;
  for (const ViewDirection& d : options.views) {
    if (!d.automatic) {
      views.push_back(make_view(d, mesh.V, options.camera));
      continue;
    }
    std::vector<Vec3> sites;
    for (const Landmark& l : landmarks.sites) sites.push_back(l.position);
    const ViewChoice choice = choose_view(mesh, sites, options.camera.up);
    const ViewScore& best = choice.scores[choice.chosen];
    progress.info("view auto: chose " + choice.direction.name + " (score " +
                  format_fixed(best.score, 2) + " of " + std::to_string(choice.scores.size()) +
                  " directions scored; repeat with --view " + choice.direction.name + ")");
    views.push_back(make_view(choice.direction, mesh.V, options.camera));
  }
  return views;
}

}  // namespace

void FeatureStageOptions::validate() const {
  if (views.empty()) throw OptionError("view", "view: at least one view is needed");
  ws::validate(features);
  ws::validate(landmarks);
  attraction.validate();
}

FeatureStage compute_feature_stage(const Model& model, const HeatGeodesics& heat,
                                   const FeatureStageOptions& options, const Progress& progress) {
  options.validate();
  const TriMesh& mesh = model.working.mesh;
  progress.report("curvature", 0.0);
  Curvature curvature = compute_curvature(mesh, options.curvature);
  progress.report("curvature", 1.0);
  progress.check_cancel();
  // Landmarks first: they do not depend on the view, and `--view auto` looks at them.
  LandmarkSet landmarks = detect_landmarks(mesh, options.landmarks, progress, &heat);
  landmarks = apply_edits(std::move(landmarks), mesh, options.edits);
  progress.check_cancel();
  return feature_lines_stage(model, heat, std::move(curvature), std::move(landmarks), options,
                             progress);
}

FeatureStage feature_lines_stage(const Model& model, const HeatGeodesics& heat,
                                 Curvature curvature, LandmarkSet landmarks,
                                 const FeatureStageOptions& options, const Progress& progress) {
  const TriMesh& mesh = model.working.mesh;
  FeatureStage out;
  out.curvature = std::move(curvature);
  out.landmarks = std::move(landmarks);
  out.views = resolve_views(mesh, out.landmarks, options, progress);
  progress.report("feature lines", 0.0);
  out.lines = compute_feature_lines(mesh, out.curvature, out.views, options.features);
  progress.report("feature lines", 1.0);
  progress.check_cancel();

  progress.report("feature distance", 0.0);
  std::vector<SurfacePolyline> polylines;
  for (const FeatureLine& l : out.lines.lines) polylines.push_back(l.points);
  if (polylines.empty()) {
    progress.warn(
        "no feature lines were found with these options: the wire is not attracted "
        "anywhere (try more feature families or lower thresholds)");
    out.distance_to_features =
        Eigen::VectorXd::Constant(mesh.num_vertices(), std::numeric_limits<double>::infinity());
  } else {
    out.distance_to_features = heat.distance_to_polylines(polylines);
  }
  out.attraction = attraction_weights(out.distance_to_features, options.attraction,
                                      model.working.mean_edge_length);
  progress.report("feature distance", 1.0);
  return out;
}

}  // namespace ws
