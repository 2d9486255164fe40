#pragma once
// The dense form of ATACOM (constraints/README.md#one-filter-step), the oracle of the fast form: SVD pseudo-inverse, full
// QR null space, orthogonal Procrustes. Shared by the tests and the benchmark.
#include <Eigen/Dense>

#include "tangent/constraints/atacom.hpp"

namespace tangent::testing {

using tangent::constraints::AtacomParams;
using tangent::constraints::slackDerivative;

struct Dense {
  Eigen::VectorXd u_aux, u_tangent;
};

// constraints/README.md#one-filter-step literally: J_u = [J_k G, A], x = -J_u^+ (ψ + λ_c c), B = Procrustes basis of null(J_u).
// Scalar = long double gives a reference more precise than either double form.
template <class Scalar = double>
Dense denseAtacom(const Eigen::VectorXd& k, const Eigen::MatrixXd& J, const Eigen::VectorXd& psi_z,
                  const Eigen::VectorXd& v_max, const Eigen::VectorXd& beta, const Eigen::VectorXd& u_rfm,
                  const AtacomParams& p) {
  using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  const Eigen::Index m = k.size(), n = v_max.size();
  Mat Ju = Mat::Zero(m, n + m);
  Vec b(m);
  Ju.leftCols(n) = (J * v_max.asDiagonal()).cast<Scalar>();
  for (Eigen::Index i = 0; i < m; ++i) {
    const double mu = std::max(-k[i], p.tau);
    Ju(i, n + i) = slackDerivative(p.slack, mu, beta[i], p.tau, p.slack_velocity);
    const double psi = p.drift_clipping ? std::max(psi_z[i], 0.0) : psi_z[i];
    b[i] = psi + p.lambda_c * (k[i] + mu);
  }
  Eigen::JacobiSVD<Mat> svd(Ju, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Vec x = -svd.solve(b);
  // null space: the last n columns of the full Q of J_u^T (J_u has full row rank because A > 0)
  Eigen::HouseholderQR<Mat> qr(Ju.transpose());
  const Mat Q = qr.householderQ() * Mat::Identity(n + m, n + m);
  const Mat Z = Q.rightCols(n);
  Eigen::JacobiSVD<Mat> procrustes(Z.topRows(n).transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Mat B = Z * (procrustes.matrixU() * procrustes.matrixV().transpose());
  return {x.head(n).template cast<double>(), (B.topRows(n) * u_rfm.cast<Scalar>()).template cast<double>()};
}


}  // namespace tangent::testing
