#include "tangent/constraints/atacom.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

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

// The symmetric eigensolver of the n != 7 path. SelfAdjointEigenSolver<MatrixXd>::compute()
// allocates once per call when it forms eigenvectors (HouseholderSequence::evalTo makes a new
// workspace vector at dynamic sizes; kinematics_alloc_test.cpp caught it), so these are its steps
// with every buffer preallocated: scale to [-1, 1], tridiagonalise, QR-iterate the tridiagonal
// matrix, V = Q V_tri. The same interface as the solver factorise() uses for n = 7.
class DynamicSymmetricEigen {
 public:
  explicit DynamicSymmetricEigen(int n)
      : tri_(n), eig_(n), diag_(n), sub_(n > 1 ? n - 1 : 0), work_(n), lambda_(n), Q_(n, n), V_(n, n) {}
  DynamicSymmetricEigen& compute(const Eigen::MatrixXd& M, int options = Eigen::ComputeEigenvectors) {
    double scale = M.cwiseAbs().maxCoeff();
    if (!(scale > 0)) scale = 1;
    tri_.compute(M / scale);
    diag_ = tri_.diagonal();
    sub_ = tri_.subDiagonal();
    eig_.computeFromTridiagonal(diag_, sub_, options);
    lambda_ = eig_.eigenvalues() * scale;
    if (options & Eigen::ComputeEigenvectors) {
      tri_.matrixQ().evalTo(Q_, work_);
      V_.noalias() = Q_ * eig_.eigenvectors();
    }
    return *this;
  }
  const Eigen::VectorXd& eigenvalues() const { return lambda_; }  // ascending
  const Eigen::MatrixXd& eigenvectors() const { return V_; }

 private:
  Eigen::Tridiagonalization<Eigen::MatrixXd> tri_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig_;
  Eigen::VectorXd diag_, sub_, work_, lambda_;
  Eigen::MatrixXd Q_, V_;
};

}  // namespace

// Everything solve() writes, sized at construction: the row buffers shared with the factorisation
// below and the n x n solvers for n != 7 (n = 7 uses fixed-size matrices on the stack).
struct AtacomCore::Work {
  Work(int n, int m)
      : Ft(Eigen::MatrixXd::Zero(n, m)),
        rf(Eigen::VectorXd::Zero(m)),
        S(Eigen::MatrixXd::Zero(n + m, n)),
        y(Eigen::VectorXd::Zero(n + m)),
        Ht(Eigen::MatrixXd::Zero(n, n)),
        h(Eigen::VectorXd::Zero(n)),
        M(n, n),
        R(n, n),
        llt(n),
        svd(n, n, Eigen::ComputeFullV),
        eig(n),
        z(n),
        x(n),
        t(n) {}
  Eigen::MatrixXd Ft;  // n x m: columns D^-1 h_i of the far rows
  Eigen::VectorXd rf;  // m: D^-1 (ψ + λ_c c)_i of the far rows
  Eigen::MatrixXd S;   // (n + m) x n: [R_0; D^-1 H_near]
  Eigen::VectorXd y;   // n + m: its right-hand side
  Eigen::MatrixXd Ht;  // n x n: H_t^T H_t of the touching rows (lower triangle)
  Eigen::VectorXd h;   // n: one row of H = J_k G
  Eigen::MatrixXd M, R;
  Eigen::LLT<Eigen::MatrixXd> llt;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd;
  DynamicSymmetricEigen eig;
  Eigen::VectorXd z, x, t;
};

namespace {

// The factorisation after the rows are sorted (see the class comment). W is AtacomCore::Work;
// MatN/VecN are n x n / n matrices: fixed-size for n = 7, preallocated in Work otherwise, so
// nothing allocates.
template <class W, class MatN, class VecN, class Llt, class Svd, class Eig>
void factorise(W& w, int n, int mf, int mn, MatN& M, MatN& R, VecN& z, VecN& x, VecN& t, Llt& llt,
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

AtacomCore::AtacomCore(int dof, int rows) : n_(dof), m_(rows), w_(std::make_unique<Work>(dof, rows)) {}
AtacomCore::~AtacomCore() = default;
AtacomCore::AtacomCore(AtacomCore&&) noexcept = default;
AtacomCore& AtacomCore::operator=(AtacomCore&&) noexcept = default;
AtacomCore::AtacomCore(const AtacomCore& other)
    : n_(other.n_),
      m_(other.m_),
      m_near_(other.m_near_),
      m_touching_(other.m_touching_),
      w_(std::make_unique<Work>(*other.w_)),
      sigma_min_(other.sigma_min_),
      sigma_max_(other.sigma_max_),
      touching_sigma_min_(other.touching_sigma_min_) {}
AtacomCore& AtacomCore::operator=(const AtacomCore& other) {
  if (this != &other) *this = AtacomCore(other);
  return *this;
}

namespace {

// σ_min of the touching rows' H from the eigenvalues of H_t^T H_t (ascending): of its n
// eigenvalues only the largest min(m_t, n) belong to singular values of H_t.
template <class Eig>
double smallestSingularValue(Eig& eig, const Eigen::MatrixXd& HtH, int n, int touching) {
  if (touching == 0) return std::numeric_limits<double>::infinity();
  eig.compute(HtH, Eigen::EigenvaluesOnly);
  const double lambda = eig.eigenvalues()[n - std::min(touching, n)];
  return std::sqrt(std::max(lambda, 0.0));
}

}  // namespace

void AtacomCore::solve(const Eigen::Ref<const Eigen::VectorXd>& k, const Eigen::Ref<const Eigen::MatrixXd>& J,
                       const Eigen::Ref<const Eigen::VectorXd>& psi_z, const Eigen::Ref<const Eigen::VectorXd>& v_max,
                       const Eigen::Ref<const Eigen::VectorXd>& beta, const Eigen::Ref<const Eigen::VectorXd>& u_rfm,
                       const AtacomParams& p, Eigen::Ref<Eigen::VectorXd> u_aux, Eigen::Ref<Eigen::VectorXd> u_tangent) {
  // where the slack derivative saturates at its upper clip (constraints/README.md#slack-variables): β μ beyond this gives
  // exactly the clipped value, so the exponential need not be evaluated. The relative margin
  // keeps the shortcut strictly inside the saturated region despite rounding.
  double saturated_beta_mu = std::numeric_limits<double>::infinity();
  if (p.slack == SlackFunction::kExp) saturated_beta_mu = std::log1p(1 / (p.tau * p.slack_velocity)) * (1 + 1e-9);
  if (p.slack == SlackFunction::kSoftCorner) saturated_beta_mu = -std::log(p.tau) * (1 + 1e-9);
  const double saturated_a = p.slack == SlackFunction::kSoftCorner ? 1 / p.tau - 1 : 1 / p.tau;
  // rows: slack, residual, slack derivative, drift (constraints/README.md#one-filter-step), sorted into far and near
  Work& w = *w_;
  int mf = 0, mn = 0, mt = 0;
  w.Ht.setZero();
  for (int i = 0; i < m_; ++i) {
    const double mu = std::max(-k[i], p.tau);
    const double c = k[i] + mu;
    const double a = beta[i] * mu > saturated_beta_mu ? saturated_a
                                                      : slackDerivative(p.slack, mu, beta[i], p.tau, p.slack_velocity);
    double psi = psi_z[i];  // J_k f = 0 for a velocity-controlled arm
    if (p.drift_clipping) psi = std::max(psi, 0.0);
    const double inv_a = 1 / a;
    auto h = w.Ft.col(mf);  // D^-1 h_i, written where a far row keeps it
    double hh = 0;
    for (int j = 0; j < n_; ++j) {
      h[j] = J(i, j) * v_max[j] * inv_a;
      hh += h[j] * h[j];
    }
    if (k[i] > -p.tau) {
      // a touching row: its h_i = (J_k G)_i joins H_t^T H_t (lower triangle), for the collapse report (constraints/README.md#when-the-tangent-basis-collapses)
      for (int j = 0; j < n_; ++j) w.h[j] = J(i, j) * v_max[j];
      for (int c2 = 0; c2 < n_; ++c2)
        for (int r2 = c2; r2 < n_; ++r2) w.Ht(r2, c2) += w.h[r2] * w.h[c2];
      ++mt;
    }
    const double r = (psi + p.lambda_c * c) * inv_a;
    if (hh <= 1) {
      w.rf[mf++] = r;
    } else {
      w.S.row(n_ + mn) = h.transpose();
      w.y[n_ + mn] = r;
      ++mn;
    }
  }
  m_near_ = mn;
  m_touching_ = mt;
  if (n_ == 7) {
    Eigen::Matrix<double, 7, 7> M, R;
    Eigen::Matrix<double, 7, 1> z, x, t;
    Eigen::LLT<Eigen::Matrix<double, 7, 7>> llt;
    Eigen::JacobiSVD<Eigen::Matrix<double, 7, 7>> svd;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 7, 7>> eig;
    factorise(w, n_, mf, mn, M, R, z, x, t, llt, svd, eig, u_rfm, u_aux, u_tangent, &sigma_min_, &sigma_max_);
    touching_sigma_min_ = smallestSingularValue(eig, w.Ht, n_, mt);
  } else {
    factorise(w, n_, mf, mn, w.M, w.R, w.z, w.x, w.t, w.llt, w.svd, w.eig, u_rfm, u_aux, u_tangent, &sigma_min_,
              &sigma_max_);
    touching_sigma_min_ = smallestSingularValue(w.eig, w.Ht, n_, mt);
  }
}

int saturate(const Eigen::Ref<const Eigen::VectorXd>& u_aux, const Eigen::Ref<const Eigen::VectorXd>& t,
             Eigen::Ref<Eigen::VectorXd> u_out, double* factor) {
  if (u_aux.cwiseAbs().maxCoeff() > 1) {
    u_out = u_aux + t;
    const double scale = u_out.cwiseAbs().maxCoeff();
    if (scale > 1) u_out /= scale;
    if (factor) *factor = scale > 1 ? 1 / scale : 1.0;
    return 2;
  }
  double s = 1;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (t[i] > 0) s = std::min(s, (1 - u_aux[i]) / t[i]);
    if (t[i] < 0) s = std::min(s, (-1 - u_aux[i]) / t[i]);
  }
  s = std::max(s, 0.0);
  u_out = u_aux + s * t;
  if (factor) *factor = s;
  return s < 1 ? 1 : 0;
}

}  // namespace tangent::constraints
