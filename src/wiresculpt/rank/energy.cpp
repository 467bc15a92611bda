#include "wiresculpt/rank/energy.h"

#include <cmath>
#include <string>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/format.h"

namespace ws {

void RankOptions::validate() const {
  if (!(sigma_factor > 0.0) || !std::isfinite(sigma_factor))
    throw OptionError(
        "sigma", "sigma must be > 0 (mean edge lengths), got " + format_shortest(sigma_factor));
  if (!(lambda >= 0.0) || !std::isfinite(lambda))
    throw OptionError("lambda", "lambda must be >= 0, got " + format_shortest(lambda));
}

Eigen::VectorXd feature_field(const Eigen::VectorXd& distance_to_features, double mean_edge_length,
                              const RankOptions& options) {
  return gaussian_field(distance_to_features, options.sigma_factor * mean_edge_length);
}

double mass_norm(const Eigen::VectorXd& f, const Eigen::VectorXd& mass) {
  return std::sqrt((f.array().square() * mass.array()).sum());
}

WireEnergy wire_energy(const Eigen::VectorXd& distance_to_wire,
                       const std::vector<std::shared_ptr<const Eigen::VectorXf>>& piece_distances,
                       const Eigen::VectorXd& feature_field, const Eigen::VectorXd& mass,
                       double mean_edge_length, const RankOptions& options) {
  const double sigma = options.sigma_factor * mean_edge_length;
  const Eigen::VectorXd fp = gaussian_field(distance_to_wire, sigma);
  Eigen::VectorXd piece_field_sum = Eigen::VectorXd::Zero(fp.size());
  for (const auto& d : piece_distances) add_gaussian_field(piece_field_sum, *d, sigma);
  WireEnergy e;
  const double nf = mass_norm(feature_field, mass);
  const double np = mass_norm(fp, mass);
  e.Ec = nf > 0.0 ? mass_norm(fp - feature_field, mass) / nf : 1.0;
  e.Er = np > 0.0 ? mass_norm(fp - piece_field_sum, mass) / np : 0.0;
  e.E = e.Ec + options.lambda * e.Er;
  return e;
}

}  // namespace ws
