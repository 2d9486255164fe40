#pragma once
// ATACOM: acting on the tangent space of the constraint manifold (Liu, Tateo, Peters et al.,
// CoRL 2021; T-RO 2024), as specified in docs/atacom.md. The fast form of §3: one QR of the
// stacked (n + m) x n matrix [I; D^-1 H] and one SVD of its n x n factor R per step, O(m n^2).
// Nothing here allocates after construction.

#include <Eigen/Core>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <string>

namespace tangent::constraints {

enum class SlackFunction { kExp, kLinear, kSoftCorner };

struct AtacomParams {
  SlackFunction slack = SlackFunction::kExp;
  double tau = 1e-3;           // slack tolerance τ (§2 step 2)
  double slack_velocity = 1.0;  // v_s (§2 step 4)
  double lambda_c = 60.0;      // error-correction gain λ_c (reference default 1/dt)
  bool drift_clipping = true;  // ψ_i <- max(ψ_i, 0) (§2 step 5)
};

// The per-row slack derivative a_i (§2 step 4) for slack μ and steepness β.
double slackDerivative(SlackFunction f, double mu, double beta, double tau, double slack_velocity);

// §2 steps 2-9 for given constraint values k (m), Jacobian J_k (m x n), drift ψ_z (m),
// joint velocity scales G = diag(v_max) and normalised policy action u_rfm (n):
//   u_aux = -M^-1 H^T D^-2 (ψ + λ_c c),  B_q = M^-1/2,  M = I + H^T D^-2 H,  H = J_k G.
class AtacomCore {
 public:
  AtacomCore(int dof, int rows);
  int dof() const { return n_; }
  int rows() const { return m_; }

  // beta: per-row β. Outputs: u_aux (n) and u_tangent = B_q u_rfm (n).
  void solve(const Eigen::Ref<const Eigen::VectorXd>& k, const Eigen::Ref<const Eigen::MatrixXd>& J_k_q,
             const Eigen::Ref<const Eigen::VectorXd>& psi_z, const Eigen::Ref<const Eigen::VectorXd>& v_max,
             const Eigen::Ref<const Eigen::VectorXd>& beta, const Eigen::Ref<const Eigen::VectorXd>& u_rfm,
             const AtacomParams& params, Eigen::Ref<Eigen::VectorXd> u_aux, Eigen::Ref<Eigen::VectorXd> u_tangent);

  // smallest singular value of R (sqrt of M's smallest eigenvalue, >= 1) and largest; B_q -> 0
  // when many rows touch (atacom.md §7)
  double sigmaMin() const { return sigma_min_; }
  double sigmaMax() const { return sigma_max_; }

 private:
  int n_, m_;
  Eigen::MatrixXd S_;       // (n + m) x n: [I; D^-1 H]
  Eigen::VectorXd a_, b_, rhs_;  // m: slack derivative, ψ + λ_c c, and D^-1 (ψ + λ_c c)
  Eigen::HouseholderQR<Eigen::MatrixXd> qr_;
  Eigen::MatrixXd R_;       // n x n
  Eigen::JacobiSVD<Eigen::MatrixXd> svd_;
  Eigen::VectorXd tmp_;        // n
  Eigen::VectorXd y_;          // n + m
  Eigen::Matrix<long double, Eigen::Dynamic, 1> r_;  // n + m, residual for the refinement
  Eigen::VectorXd x_, g_;      // n
  Eigen::VectorXd workspace_;  // Householder application
  double sigma_min_ = 1, sigma_max_ = 1;
};

// §2 step 10: keep |u|_inf <= 1. Scales the tangential part by the largest s in [0, 1] with
// u_aux + s t in the box; when u_aux alone is outside, scales the whole vector (direction kept).
// Returns 0 when nothing was scaled, 1 when the tangent part was scaled, 2 when everything was.
int saturate(const Eigen::Ref<const Eigen::VectorXd>& u_aux, const Eigen::Ref<const Eigen::VectorXd>& u_tangent,
             Eigen::Ref<Eigen::VectorXd> u_out);

}  // namespace tangent::constraints
