// Scalar fields over a mesh's vertices built from distances: the Gaussian field of the ranking
// (docs/method.md §7), g(x) = exp(-x^2 / (2 sigma^2)), one function for every stage that needs it.
#pragma once

#include <Eigen/Core>

namespace ws {

// g(x) per vertex; non-finite distances give 0.
Eigen::VectorXd gaussian_field(const Eigen::VectorXd& distance, double sigma);

// out += g(x) per vertex, for distances kept in single precision (out and distance the same size).
void add_gaussian_field(Eigen::VectorXd& out, const Eigen::VectorXf& distance, double sigma);

}  // namespace ws
