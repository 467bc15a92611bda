#include "wiresculpt/pipeline/features_stage.h"

#include <limits>

#include "wiresculpt/core/error.h"

namespace ws {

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
  FeatureStage out;
  for (const ViewDirection& d : options.views)
    out.views.push_back(make_view(d, mesh.V, options.camera));

  progress.report("curvature", 0.0);
  out.curvature = compute_curvature(mesh, options.curvature);
  progress.report("curvature", 1.0);
  progress.check_cancel();

  progress.report("feature lines", 0.0);
  out.lines = compute_feature_lines(mesh, out.curvature, out.views, options.features);
  progress.report("feature lines", 1.0);
  progress.check_cancel();

  out.landmarks = detect_landmarks(mesh, options.landmarks, progress, &heat);
  out.landmarks = apply_edits(std::move(out.landmarks), mesh, options.edits);
  progress.check_cancel();

  progress.report("feature distance", 0.0);
  std::vector<SurfacePolyline> polylines;
  for (const FeatureLine& l : out.lines.lines) polylines.push_back(l.points);
  if (polylines.empty()) {
    progress.warn(
        "no feature lines were found with these options: the wire is not attracted "
        "anywhere (try --features with more families or lower thresholds)");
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
