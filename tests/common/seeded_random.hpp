#pragma once
// Seeded random matrices for tests. Eigen's DenseBase::Random() draws from the global std::rand(),
// whose state depends on every earlier test in the binary (and on test order and filters), so a
// failure could not be replayed. Tests use these instead; cli.lint_no_unseeded_random checks that
// no test calls Eigen's Random().
#include <Eigen/Core>

#include <random>

namespace tangent::testing {

// rows x cols entries uniform in [lo, hi)
inline Eigen::MatrixXd uniformMatrix(std::mt19937& rng, Eigen::Index rows, Eigen::Index cols, double lo = -1,
                                     double hi = 1) {
  std::uniform_real_distribution<double> u(lo, hi);
  return Eigen::MatrixXd::NullaryExpr(rows, cols, [&]() { return u(rng); });
}

inline Eigen::VectorXd uniformVector(std::mt19937& rng, Eigen::Index n, double lo = -1, double hi = 1) {
  return uniformMatrix(rng, n, 1, lo, hi);
}

}  // namespace tangent::testing
