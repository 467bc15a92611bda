#include "wiresculpt/geometry/fields.h"

#include <cmath>

namespace ws {

Eigen::VectorXd gaussian_field(const Eigen::VectorXd& distance, double sigma) {
  Eigen::VectorXd g(distance.size());
  const double k = 1.0 / (2.0 * sigma * sigma);
  for (Eigen::Index i = 0; i < distance.size(); ++i)
    g[i] = std::isfinite(distance[i]) ? std::exp(-distance[i] * distance[i] * k) : 0.0;
  return g;
}

void add_gaussian_field(Eigen::VectorXd& out, const Eigen::VectorXf& distance, double sigma) {
  const double k = 1.0 / (2.0 * sigma * sigma);
  for (Eigen::Index i = 0; i < distance.size(); ++i) {
    const double x = distance[i];
    if (std::isfinite(x)) out[i] += std::exp(-x * x * k);
  }
}

}  // namespace ws
