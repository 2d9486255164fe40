#include "tangent/constraints/atacom.hpp"

#include <algorithm>
#include <cmath>

namespace tangent::constraints {

double slackDerivative(SlackFunction f, double mu, double beta, double tau, double slack_velocity) {
  switch (f) {
    case SlackFunction::kExp:
      return std::clamp(slack_velocity * std::expm1(beta * mu), tau, 1 / tau);
    case SlackFunction::kLinear:
      return std::clamp(slack_velocity * beta * mu, tau, 1 / tau);
    case SlackFunction::kSoftCorner:
      return 1 / std::max(std::exp(-beta * mu), tau) - 1;
  }
  return tau;
}

AtacomCore::AtacomCore(int dof, int rows)
    : n_(dof),
      m_(rows),
      S_(dof + rows, dof),
      a_(rows),
      b_(rows),
      rhs_(rows),
      qr_(dof + rows, dof),
      R_(dof, dof),
      svd_(dof, dof, Eigen::ComputeFullU | Eigen::ComputeFullV),
      tmp_(dof),
      y_(dof + rows),
      r_(dof + rows),
      x_(dof),
      g_(dof),
      workspace_(1) {}

void AtacomCore::solve(const Eigen::Ref<const Eigen::VectorXd>& k, const Eigen::Ref<const Eigen::MatrixXd>& J,
                       const Eigen::Ref<const Eigen::VectorXd>& psi_z, const Eigen::Ref<const Eigen::VectorXd>& v_max,
                       const Eigen::Ref<const Eigen::VectorXd>& beta, const Eigen::Ref<const Eigen::VectorXd>& u_rfm,
                       const AtacomParams& p, Eigen::Ref<Eigen::VectorXd> u_aux, Eigen::Ref<Eigen::VectorXd> u_tangent) {
  // rows: slack, residual, slack derivative, drift (§2 steps 2-5)
  S_.topRows(n_).setIdentity();
  for (int i = 0; i < m_; ++i) {
    const double mu = std::max(-k[i], p.tau);
    const double c = k[i] + mu;
    a_[i] = slackDerivative(p.slack, mu, beta[i], p.tau, p.slack_velocity);
    double psi = psi_z[i];  // J_k f = 0 for a velocity-controlled arm
    if (p.drift_clipping) psi = std::max(psi, 0.0);
    // D^-1 H row and D^-1 (ψ + λ_c c): the stacked system keeps 1/a up to 1/τ well conditioned
    S_.row(n_ + i) = J.row(i).cwiseProduct(v_max.transpose()) / a_[i];
    b_[i] = psi + p.lambda_c * c;
    rhs_[i] = b_[i] / a_[i];
  }
  // M = R^T R = I + H^T D^-2 H without forming normal equations (§3)
  qr_.compute(S_);
  R_ = qr_.matrixQR().topRows(n_).triangularView<Eigen::Upper>();
  svd_.compute(R_);
  const auto& sigma = svd_.singularValues();
  sigma_max_ = sigma[0];
  sigma_min_ = sigma[n_ - 1];
  const auto& V = svd_.matrixV();
  // u_aux = -M^-1 H^T D^-2 (ψ + λ_c c) = -M^-1 S^T [0; r] with r = D^-1 (ψ + λ_c c): the least-squares
  // solution of S x = [0; r], solved through the QR as R x = (Q^T [0; r])_top. Forming
  // H^T D^-2 (...) and dividing by Σ^2 instead loses ~6 digits when a row touches at τ = 1e-6.
  y_.head(n_).setZero();
  y_.tail(m_) = rhs_;
  qr_.householderQ().adjoint().applyThisOnTheLeft(y_, workspace_);
  x_ = y_.head(n_);
  R_.triangularView<Eigen::Upper>().solveInPlace(x_);
  u_aux = -x_;
  // B_q u_rfm = M^-1/2 u_rfm = V Σ^-1 V^T u_rfm
  tmp_.noalias() = V.transpose() * u_rfm;
  tmp_.array() /= sigma.array();
  u_tangent.noalias() = V * tmp_;
}

int saturate(const Eigen::Ref<const Eigen::VectorXd>& u_aux, const Eigen::Ref<const Eigen::VectorXd>& t,
             Eigen::Ref<Eigen::VectorXd> u_out) {
  if (u_aux.cwiseAbs().maxCoeff() > 1) {
    u_out = u_aux + t;
    const double scale = u_out.cwiseAbs().maxCoeff();
    if (scale > 1) u_out /= scale;
    return 2;
  }
  double s = 1;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (t[i] > 0) s = std::min(s, (1 - u_aux[i]) / t[i]);
    if (t[i] < 0) s = std::min(s, (-1 - u_aux[i]) / t[i]);
  }
  s = std::max(s, 0.0);
  u_out = u_aux + s * t;
  return s < 1 ? 1 : 0;
}

}  // namespace tangent::constraints
