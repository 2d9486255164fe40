#include "tangent/constraints/atacom.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

namespace {

// The factorisation after the rows are sorted (see the class comment). MatN/VecN are n x n / n
// matrices: fixed-size for n = 7, preallocated members otherwise, so nothing allocates.
template <class MatN, class VecN, class Llt, class Svd, class Eig>
void factorise(AtacomCore::Work& w, int n, int mf, int mn, MatN& M, MatN& R, VecN& z, VecN& x, VecN& t, Llt& llt,
               Svd& svd, Eig& eig, const Eigen::Ref<const Eigen::VectorXd>& u_rfm, Eigen::Ref<Eigen::VectorXd> u_aux,
               Eigen::Ref<Eigen::VectorXd> u_tangent, double* sigma_min, double* sigma_max) {
  // far rows in normal-equation form: M_far = I + F F^T, its right-hand side F r_far
  M.setIdentity();
  if (mf > 0) {
    M.template selfadjointView<Eigen::Lower>().rankUpdate(w.Ft.leftCols(mf));
    z.noalias() = w.Ft.leftCols(mf) * w.rf.head(mf);
  } else {
    z.setZero();
  }
  llt.compute(M);  // M_far >= I: always positive definite
  // the least-squares problem over the far rows is |R_0 x - R_0^-T z|^2 + const, R_0 = L^T
  llt.matrixL().solveInPlace(z);
  w.S.topRows(n) = llt.matrixU();
  w.y.head(n) = z;
  // Householder reflections that fold the near rows into the triangular top. Column j's entries
  // below the diagonal are zero in the top block (untouched so far), so reflector j only mixes
  // row j with the near rows.
  const int rows = n + mn;
  for (int j = 0; j < n && mn > 0; ++j) {
    double sigma = 0;
    for (int r = n; r < rows; ++r) sigma += w.S(r, j) * w.S(r, j);
    if (sigma == 0) continue;
    const double x0 = w.S(j, j);
    const double norm = std::sqrt(x0 * x0 + sigma);
    const double alpha = x0 > 0 ? -norm : norm;
    const double v0 = x0 - alpha;
    const double scale = 2 / (v0 * v0 + sigma);
    for (int c = j + 1; c < n; ++c) {
      double dot = v0 * w.S(j, c);
      for (int r = n; r < rows; ++r) dot += w.S(r, j) * w.S(r, c);
      dot *= scale;
      w.S(j, c) -= dot * v0;
      for (int r = n; r < rows; ++r) w.S(r, c) -= dot * w.S(r, j);
    }
    double dot = v0 * w.y[j];
    for (int r = n; r < rows; ++r) dot += w.S(r, j) * w.y[r];
    dot *= scale;
    w.y[j] -= dot * v0;
    for (int r = n; r < rows; ++r) w.y[r] -= dot * w.S(r, j);
    w.S(j, j) = alpha;
    for (int r = n; r < rows; ++r) w.S(r, j) = 0;
  }
  R = w.S.topRows(n).template triangularView<Eigen::Upper>();
  // u_aux = -M^-1 H^T D^-2 (ψ + λ_c c) = -x with R x = (Q^T [0; r])_top
  x = w.y.head(n);
  R.template triangularView<Eigen::Upper>().solveInPlace(x);
  u_aux = -x;
  // B_q u_rfm = M^-1/2 u_rfm = V Σ^-1 V^T u_rfm with R = U Σ V^T (M = R^T R). While |R|_F <= 1e3
  // the symmetric eigensolver on M = R^T R is accurate to eps |M| <= 2e-10 against eigenvalues >= 1
  // and several times cheaper than a Jacobi SVD; beyond that (rows touching at small τ) only the
  // SVD of R keeps the precision.
  if (R.squaredNorm() <= 1e6) {
    M.noalias() = R.transpose() * R;
    eig.compute(M);
    const auto& lambda = eig.eigenvalues();  // ascending
    *sigma_min = std::sqrt(lambda[0]);
    *sigma_max = std::sqrt(lambda[n - 1]);
    t.noalias() = eig.eigenvectors().transpose() * u_rfm;
    t.array() /= lambda.array().sqrt();
    u_tangent.noalias() = eig.eigenvectors() * t;
    return;
  }
  svd.compute(R, Eigen::ComputeFullV);
  const auto& sigma = svd.singularValues();
  *sigma_max = sigma[0];
  *sigma_min = sigma[n - 1];
  t.noalias() = svd.matrixV().transpose() * u_rfm;
  t.array() /= sigma.array();
  u_tangent.noalias() = svd.matrixV() * t;
}

}  // namespace

AtacomCore::AtacomCore(int dof, int rows)
    : n_(dof),
      m_(rows),
      M_(dof, dof),
      R_(dof, dof),
      llt_(dof),
      svd_(dof, dof, Eigen::ComputeFullV),
      eig_(dof),
      z_(dof),
      x_(dof),
      t_(dof) {
  w_.Ft.setZero(dof, rows);
  w_.rf.setZero(rows);
  w_.S.setZero(dof + rows, dof);
  w_.y.setZero(dof + rows);
}

void AtacomCore::solve(const Eigen::Ref<const Eigen::VectorXd>& k, const Eigen::Ref<const Eigen::MatrixXd>& J,
                       const Eigen::Ref<const Eigen::VectorXd>& psi_z, const Eigen::Ref<const Eigen::VectorXd>& v_max,
                       const Eigen::Ref<const Eigen::VectorXd>& beta, const Eigen::Ref<const Eigen::VectorXd>& u_rfm,
                       const AtacomParams& p, Eigen::Ref<Eigen::VectorXd> u_aux, Eigen::Ref<Eigen::VectorXd> u_tangent) {
  // where the slack derivative saturates at its upper clip (§2 step 4): β μ beyond this gives
  // exactly the clipped value, so the exponential need not be evaluated. The relative margin
  // keeps the shortcut strictly inside the saturated region despite rounding.
  double saturated_beta_mu = std::numeric_limits<double>::infinity();
  if (p.slack == SlackFunction::kExp) saturated_beta_mu = std::log1p(1 / (p.tau * p.slack_velocity)) * (1 + 1e-9);
  if (p.slack == SlackFunction::kSoftCorner) saturated_beta_mu = -std::log(p.tau) * (1 + 1e-9);
  const double saturated_a = p.slack == SlackFunction::kSoftCorner ? 1 / p.tau - 1 : 1 / p.tau;
  // rows: slack, residual, slack derivative, drift (§2 steps 2-5), sorted into far and near
  int mf = 0, mn = 0;
  for (int i = 0; i < m_; ++i) {
    const double mu = std::max(-k[i], p.tau);
    const double c = k[i] + mu;
    const double a = beta[i] * mu > saturated_beta_mu ? saturated_a
                                                      : slackDerivative(p.slack, mu, beta[i], p.tau, p.slack_velocity);
    double psi = psi_z[i];  // J_k f = 0 for a velocity-controlled arm
    if (p.drift_clipping) psi = std::max(psi, 0.0);
    const double inv_a = 1 / a;
    auto h = w_.Ft.col(mf);  // D^-1 h_i, written where a far row keeps it
    double hh = 0;
    for (int j = 0; j < n_; ++j) {
      h[j] = J(i, j) * v_max[j] * inv_a;
      hh += h[j] * h[j];
    }
    const double r = (psi + p.lambda_c * c) * inv_a;
    if (hh <= 1) {
      w_.rf[mf++] = r;
    } else {
      w_.S.row(n_ + mn) = h.transpose();
      w_.y[n_ + mn] = r;
      ++mn;
    }
  }
  m_near_ = mn;
  if (n_ == 7) {
    Eigen::Matrix<double, 7, 7> M, R;
    Eigen::Matrix<double, 7, 1> z, x, t;
    Eigen::LLT<Eigen::Matrix<double, 7, 7>> llt;
    Eigen::JacobiSVD<Eigen::Matrix<double, 7, 7>> svd;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 7, 7>> eig;
    factorise(w_, n_, mf, mn, M, R, z, x, t, llt, svd, eig, u_rfm, u_aux, u_tangent, &sigma_min_, &sigma_max_);
  } else {
    factorise(w_, n_, mf, mn, M_, R_, z_, x_, t_, llt_, svd_, eig_, u_rfm, u_aux, u_tangent, &sigma_min_, &sigma_max_);
  }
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
