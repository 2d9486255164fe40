#pragma once
// The one finite-difference check every analytic Jacobian in this project goes through:
// central differences, step h, compared entry-wise with an absolute + relative tolerance.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <functional>

namespace tangent::testing {

inline ::testing::AssertionResult jacobianMatchesFiniteDifferences(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::MatrixXd& J,
    const Eigen::VectorXd& x, double h = 1e-6, double tolerance = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  if (J.rows() != f0.size() || J.cols() != x.size())
    return ::testing::AssertionFailure() << "Jacobian is " << J.rows() << "x" << J.cols()
                                         << ", expected " << f0.size() << "x" << x.size();
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const Eigen::VectorXd column = (f(xp) - f(xm)) / (2 * h);
    for (Eigen::Index i = 0; i < f0.size(); ++i) {
      const double err = std::abs(column[i] - J(i, j));
      if (err > tolerance * (1 + std::abs(column[i])))
        return ::testing::AssertionFailure() << "J(" << i << "," << j << ") = " << J(i, j)
                                             << ", finite difference " << column[i];
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace tangent::testing
