#pragma once
// ATACOM: acting on the tangent space of the constraint manifold (Liu, Tateo, Peters et al.,
// CoRL 2021; T-RO 2024), as specified in constraints/README.md#the-atacom-filter. The fast form of §3: a triangular
// factor R of the stacked (n + m) x n matrix [I; D^-1 H] and one SVD of R per step, O(m n^2).
// Nothing here allocates after construction.

#include <Eigen/Core>

#include <limits>
#include <memory>

namespace tangent::constraints {

enum class SlackFunction { kExp, kLinear, kSoftCorner };

struct AtacomParams {
  SlackFunction slack = SlackFunction::kExp;
  double tau = 1e-3;           // slack tolerance τ (constraints/README.md#slack-variables)
  double slack_velocity = 1.0;  // v_s (constraints/README.md#slack-variables)
  double lambda_c = 60.0;      // error-correction gain λ_c (reference default 1/dt)
  bool drift_clipping = true;  // ψ_i <- max(ψ_i, 0) (constraints/README.md#error-correction-and-drift)
};

// The per-row slack derivative a_i (constraints/README.md#slack-variables) for slack μ and steepness β.
double slackDerivative(SlackFunction f, double mu, double beta, double tau, double slack_velocity);

// Steps 2-9 of constraints/README.md#one-filter-step for given constraint values k (m), Jacobian J_k (m x n), drift ψ_z (m),
// joint velocity scales G = diag(v_max) and normalised policy action u_rfm (n):
//   u_aux = -M^-1 H^T D^-2 (ψ + λ_c c),  B_q = M^-1/2,  M = I + H^T D^-2 H,  H = J_k G.
//
// How (constraints/README.md#the-fast-form: exactly, in a cheaper order): u_aux is the least-squares solution of S x = [0; r] with
// S = [I; D^-1 H], r = D^-1 (ψ + λ_c c), and M = S^T S. Rows whose rank-one term is small
// (|h_i| / a_i <= 1, every row far from its boundary, where a_i is at or near 1/τ) are summed in
// normal-equation form, M_far = I + Σ h_i h_i^T / a_i^2, which is well conditioned (eigenvalues
// in [1, 1 + Σ |h_i|^2 / a_i^2]), and factored by Cholesky, M_far = R_0^T R_0. Only the remaining
// rows, the ones whose 1/a_i reaches up to 1/τ, go through Householder reflections of the stacked
// [R_0; D^-1 H_near] that keep its triangular top, so that the ill-conditioned part never meets
// the normal equations (the precision issue in constraints/README.md#the-fast-form). Far rows are not skipped: every row
// contributes. Then B_q u = V Σ^-1 V^T u from the SVD of the n x n factor R (or, while |R|_F <=
// 1e3, from the eigenvectors of M = R^T R, equally precise there and cheaper). Cost O(m n^2) with
// a small constant; fixed-size matrices for n = 7.
class AtacomCore {
 public:
  AtacomCore(int dof, int rows);
  ~AtacomCore();
  AtacomCore(AtacomCore&&) noexcept;
  AtacomCore& operator=(AtacomCore&&) noexcept;
  AtacomCore(const AtacomCore& other);
  AtacomCore& operator=(const AtacomCore& other);

  int dof() const { return n_; }
  int rows() const { return m_; }

  // beta: per-row β. Outputs: u_aux (n) and u_tangent = B_q u_rfm (n).
  void solve(const Eigen::Ref<const Eigen::VectorXd>& k, const Eigen::Ref<const Eigen::MatrixXd>& J_k_q,
             const Eigen::Ref<const Eigen::VectorXd>& psi_z, const Eigen::Ref<const Eigen::VectorXd>& v_max,
             const Eigen::Ref<const Eigen::VectorXd>& beta, const Eigen::Ref<const Eigen::VectorXd>& u_rfm,
             const AtacomParams& params, Eigen::Ref<Eigen::VectorXd> u_aux, Eigen::Ref<Eigen::VectorXd> u_tangent);

  // smallest singular value of R (sqrt of M's smallest eigenvalue, >= 1) and largest; B_q -> 0
  // when many rows touch (constraints/README.md#when-the-tangent-basis-collapses)
  double sigmaMin() const { return sigma_min_; }
  double sigmaMax() const { return sigma_max_; }
  // rows that went through the reflections at the last solve (the rest were summed)
  int nearRows() const { return m_near_; }
  // The touching rows of the last solve (k > -τ, violated ones included) and the smallest singular
  // value of their H = J_k G (m_t x n, rows in the units of k per unit of normalised action: m/s
  // for sphere rows at full joint speed), over its min(m_t, n) singular values. Small when the
  // touching rows are (nearly) dependent or one cannot be moved off at this q: a kinematic
  // singularity (constraints/README.md#when-the-tangent-basis-collapses), where error correction
  // has no direction to push along. From the
  // eigenvalues of H^T H, so resolved down to about 1e-8 of H's largest singular value; +infinity
  // when no row touches.
  int touchingRows() const { return m_touching_; }
  double touchingSigmaMin() const { return touching_sigma_min_; }

 private:
  // buffers and solvers sized at construction (atacom.cpp), kept out of this header; copies
  // copy them, solve() allocates nothing
  struct Work;
  int n_, m_, m_near_ = 0, m_touching_ = 0;
  std::unique_ptr<Work> w_;
  double sigma_min_ = 1, sigma_max_ = 1, touching_sigma_min_ = std::numeric_limits<double>::infinity();
};

// constraints/README.md#velocity-limits-and-output-scaling: keep |u|_inf <= 1. Scales the tangential part by the largest s in [0, 1] with
// u_aux + s t in the box; when u_aux alone is outside, scales the whole vector (direction kept).
// Returns 0 when nothing was scaled, 1 when the tangent part was scaled, 2 when everything was.
// `factor` (optional) receives the factor applied: s (1 when nothing was scaled), or for 2 the
// uniform 1 / |u_aux + u_tangent|_inf (1 when that is already inside the box).
int saturate(const Eigen::Ref<const Eigen::VectorXd>& u_aux, const Eigen::Ref<const Eigen::VectorXd>& u_tangent,
             Eigen::Ref<Eigen::VectorXd> u_out, double* factor = nullptr);

}  // namespace tangent::constraints
