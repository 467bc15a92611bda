#include "wiresculpt/rank/energy.h"

#include <cmath>
#include <string>

#include "wiresculpt/core/error.h"

namespace ws {

void RankOptions::validate() const {
  if (!(sigma_factor > 0.0) || !std::isfinite(sigma_factor))
    throw OptionError("the Gaussian sigma factor must be > 0, got " + std::to_string(sigma_factor));
  if (!(lambda >= 0.0) || !std::isfinite(lambda))
    throw OptionError("--lambda must be >= 0, got " + std::to_string(lambda));
}

Eigen::VectorXd gaussian_field(const Eigen::VectorXd& distance, double sigma) {
  Eigen::VectorXd g(distance.size());
  const double k = 1.0 / (2.0 * sigma * sigma);
  for (Eigen::Index i = 0; i < distance.size(); ++i)
    g[i] = std::isfinite(distance[i]) ? std::exp(-distance[i] * distance[i] * k) : 0.0;
  return g;
}

double mass_norm(const Eigen::VectorXd& f, const Eigen::VectorXd& mass) {
  return std::sqrt((f.array().square() * mass.array()).sum());
}

WireEnergy wire_energy(const Eigen::VectorXd& distance_to_wire,
                       const Eigen::VectorXd& piece_field_sum, const Eigen::VectorXd& feature_field,
                       const Eigen::VectorXd& mass, double mean_edge_length,
                       const RankOptions& options) {
  const Eigen::VectorXd fp =
      gaussian_field(distance_to_wire, options.sigma_factor * mean_edge_length);
  WireEnergy e;
  const double nf = mass_norm(feature_field, mass);
  const double np = mass_norm(fp, mass);
  e.Ec = nf > 0.0 ? mass_norm(fp - feature_field, mass) / nf : 1.0;
  e.Er = np > 0.0 ? mass_norm(fp - piece_field_sum, mass) / np : 0.0;
  e.E = e.Ec + options.lambda * e.Er;
  return e;
}

}  // namespace ws
