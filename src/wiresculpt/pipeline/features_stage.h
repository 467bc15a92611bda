// The feature stage (docs/method.md §3-5): curvature on the working mesh, feature lines from the
// chosen views, landmark sites with the user's edits, the heat-method distance to the feature
// lines and the attraction weights the route stage warps the surface with.
#pragma once

#include <vector>

#include "wiresculpt/features/curvature.h"
#include "wiresculpt/features/feature_lines.h"
#include "wiresculpt/features/view.h"
#include "wiresculpt/geometry/heat_geodesics.h"
#include "wiresculpt/landmarks/landmarks.h"
#include "wiresculpt/pipeline/model.h"
#include "wiresculpt/route/weights.h"

namespace ws {

struct FeatureStageOptions {
  std::vector<ViewDirection> views{ViewDirection{}};  // the front view by default
  CameraOptions camera;
  CurvatureOptions curvature;
  FeatureOptions features;
  LandmarkOptions landmarks;
  LandmarkEdits edits;           // removals (indices into the detected sites) first, then additions
  AttractionOptions attraction;  // a, b

  void validate() const;  // throws OptionError naming the option
};

struct FeatureStage {
  std::vector<View> views;
  Curvature curvature;
  FeatureLines lines;
  LandmarkSet landmarks;
  Eigen::VectorXd distance_to_features;  // #V_working; +inf everywhere when there are no lines
  Eigen::VectorXd attraction;            // #V_working, w = L(x) of docs/method.md §5
};

// Runs the stage on the model's working mesh with a solver factored on it. Progress stages
// "curvature", "feature lines", "landmarks", "feature distance".
FeatureStage compute_feature_stage(const Model& model, const HeatGeodesics& heat,
                                   const FeatureStageOptions& options,
                                   const Progress& progress = {});

// The part after curvature and landmarks (which a live session caches apart): the views (an
// "auto" view chosen from the landmark sites and reported), the feature lines, the distance to
// them and the attraction weights. Progress stages "feature lines", "feature distance".
FeatureStage feature_lines_stage(const Model& model, const HeatGeodesics& heat, Curvature curvature,
                                 LandmarkSet landmarks, const FeatureStageOptions& options,
                                 const Progress& progress = {});

}  // namespace ws
