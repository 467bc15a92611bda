#include "wiresculpt/route/weights.h"

#include <cmath>
#include <string>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/format.h"

namespace ws {

void AttractionOptions::validate() const {
  if (!(std::isfinite(a) && a >= 0.0 && a <= 2.0))
    throw OptionError("a", "a must be in [0, 2], got " + format_shortest(a));
  if (!(std::isfinite(b) && b >= 0.0))
    throw OptionError("b", "b must be >= 0, got " + format_shortest(b));
}

void RepulsionOptions::validate() const {
  if (!(std::isfinite(a_star) && a_star >= 0.0 && a_star < 2.0))
    throw OptionError("a-star", "a-star must be in [0, 2), got " + format_shortest(a_star) +
                                    " (at 2 the repulsion weight would vanish on the wire)");
  if (!(std::isfinite(b_star) && b_star >= 0.0))
    throw OptionError("b-star", "b-star must be >= 0, got " + format_shortest(b_star));
}

double logistic_weight(double x, double a, double b, double mean_edge_length) {
  if (!std::isfinite(x)) return 1.0;
  const double s = b * x / mean_edge_length;
  return a / (1.0 + std::exp(-s)) + (1.0 - a);
}

Eigen::VectorXd logistic_weights(const Eigen::VectorXd& distances, double a, double b,
                                 double mean_edge_length) {
  Eigen::VectorXd w(distances.size());
  for (Eigen::Index i = 0; i < distances.size(); ++i)
    w[i] = logistic_weight(distances[i], a, b, mean_edge_length);
  return w;
}

}  // namespace ws
