// Ranking of complete wires (WireRoom, Yang et al. 2021, §4.4; docs/method.md §7). Gaussian fields
// g(x) = exp(-x^2 / (2 sigma^2)) over the vertices, sigma = 4 l-bar, from the distance x to the
// feature lines (F_f), to the whole wire (F_p) and to each piece of it (F_dp). Norms are L2
// weighted by the lumped mass matrix, so the resolution of the working mesh does not change them.
//   E_c = |F_p - F_f| / |F_f|          does the wire follow the feature lines?
//   E_r = |F_p - sum F_dp| / |F_p|     does the wire repeat itself?
//   E   = E_c + lambda E_r
// Both terms are divided by the norm of the field they compare against, so they do not depend on
// the model's size. What they are worth: E_c = 0 for a wire lying on every feature line and
// nowhere else; for a wire away from all of them (disjoint fields) E_c = sqrt(1 + rho^2) with
// rho = |F_p| / |F_f|, so a long wire far from the lines scores worse than a short one. E_r = 1
// for a wire made of two pieces lying on each other, and a little above 0 for a wire that never
// repeats itself, because neighbouring pieces' fields overlap where they join. lambda = 1 then
// weighs the terms comparably (docs/method.md §7).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "wiresculpt/geometry/fields.h"

namespace ws {

struct RankOptions {
  double sigma_factor = 4.0;  // sigma = sigma_factor * mean edge length
  double lambda = 1.0;        // weight of the redundancy term, >= 0

  void validate() const;  // throws OptionError naming the option
};

struct WireEnergy {
  double E = 0.0;
  double Ec = 0.0;
  double Er = 0.0;
};

// sqrt(f^T M f) with M the lumped mass (its diagonal given).
double mass_norm(const Eigen::VectorXd& f, const Eigen::VectorXd& mass);

// The energy of a wire from its distance field, the distance field of each of its pieces (all
// per vertex), the feature field F_f (feature_field below, with the same options) and the mass
// diagonal. sigma = options.sigma_factor * mean_edge_length is the one sigma of the ranking: the
// search keeps distances, not fields, so it has none of its own.
WireEnergy wire_energy(const Eigen::VectorXd& distance_to_wire,
                       const std::vector<std::shared_ptr<const Eigen::VectorXf>>& piece_distances,
                       const Eigen::VectorXd& feature_field, const Eigen::VectorXd& mass,
                       double mean_edge_length, const RankOptions& options);

// The feature field F_f of the ranking: gaussian_field of the distance to the feature lines.
Eigen::VectorXd feature_field(const Eigen::VectorXd& distance_to_features, double mean_edge_length,
                              const RankOptions& options);

}  // namespace ws
