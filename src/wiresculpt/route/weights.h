// Implicit warping of the surface by feature attraction and path repulsion (WireRoom, Yang et
// al. 2021, §4.2; docs/method.md §5). Edge lengths shrink near feature lines and grow near the path
// built so far, so shortest paths on the warped surface follow features and avoid repeating.
#pragma once

#include <Eigen/Core>

namespace ws {

// The attraction of the feature lines (params keys "a", "b"): owned by the feature stage, which
// computes the attraction weights.
struct AttractionOptions {
  double a = 1.8;  // attraction range, in [0, 2]: on a feature line w = 1 - a/2
  double b = 0.5;  // attraction steepness, in [0, inf): larger = narrower attraction

  // Throws OptionError naming the first key out of range.
  void validate() const;
};

// The repulsion of the wire built so far (params keys "a-star", "b-star"): owned by the search.
struct RepulsionOptions {
  double a_star = 1.98;  // repulsion range, in [0, 2)
  double b_star = 0.5;   // repulsion steepness, in [0, inf)

  // Throws OptionError naming the first key out of range.
  void validate() const;
};

// The modified logistic L(x) = a / (1 + exp(-b x / l)) + (1 - a), with x a distance and l the
// mean edge length: L(0) = 1 - a/2, L(inf) = 1; b = 0 gives the constant 1 - a/2.
double logistic_weight(double x, double a, double b, double mean_edge_length);

// w_i = L(x_i) for every vertex, from distances x (non-finite distances count as infinitely far).
Eigen::VectorXd logistic_weights(const Eigen::VectorXd& distances, double a, double b,
                                 double mean_edge_length);

// Attraction weights w from distances to the feature lines.
inline Eigen::VectorXd attraction_weights(const Eigen::VectorXd& distance_to_features,
                                          const AttractionOptions& o, double mean_edge_length) {
  return logistic_weights(distance_to_features, o.a, o.b, mean_edge_length);
}

// Repulsion weights w* from distances to the path built so far.
inline Eigen::VectorXd repulsion_weights(const Eigen::VectorXd& distance_to_path,
                                         const RepulsionOptions& o, double mean_edge_length) {
  return logistic_weights(distance_to_path, o.a_star, o.b_star, mean_edge_length);
}

// Warped length of edge ij: (w_i + w_j) / (w*_i + w*_j) * l_ij; with no repulsion (w* = 1):
// (w_i + w_j) / 2 * l_ij.
inline double warped_length(double l, double wi, double wj, double wsi, double wsj) {
  return (wi + wj) / (wsi + wsj) * l;
}

}  // namespace ws
