// The fast form (constraints/README.md#the-fast-form) against the dense form (constraints/README.md#one-filter-step) (SVD pseudo-inverse, full QR null space,
// orthogonal Procrustes) on thousands of random problems, including rows at the tolerance, more
// touching rows than joints and singular arms.
#include "tangent/constraints/atacom.hpp"

#include "../common/dense_atacom.hpp"
#include "../common/scenarios.hpp"
#include "../common/seeded_random.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

namespace tangent::constraints {
namespace {

using tangent::testing::Dense;
using tangent::testing::denseAtacom;
using namespace tangent::testing;

int trials() {
  const char* env = std::getenv("TANGENT_ATACOM_TRIALS");
  return env ? std::max(1, std::atoi(env)) : 3000;
}

// Where the 1e-7 agreement of constraints/README.md#the-fast-form applies and where it cannot. The 1e-7 is the dense form's own precision
// at τ = 1e-6 and holds while cond(S) = σ_max(R) / σ_min(R) <= 1e5, S = [I; D^-1 H]. Rows touching
// at τ = 1e-6 put 1/a_i up to 1e6 into S, so cond(S) reaches ~4e6 in these trials. No double
// precision method does better than its condition number times machine epsilon there: a
// backward-stable solve gets B_q u_rfm to about cond(S) · eps (4e6 · 2.2e-16 ≈ 1e-9), and u_aux, a
// least-squares solution with a large residual (error correction against a direction the rows
// cannot move, e.g. a singular J), to about cond(S)^2 · eps · η (Golub & Van Loan, §5.3; η = |S x -
// b| / (|S| |x|)): ≈ 3e-3 · η at cond(S) = 4e6. Measured against long double, the worst errors are
// 3.5e-5 (fast) and 3.0e-5 (dense), both at cond(S) ≈ 4e6 with a singular J: the two double forms
// lose the same, so it is the conditioning, not the algorithm. Hence 1e-4, about 3x the worst seen,
// and only against the long double reference; the largest cond(S) of the run is printed.
constexpr double kIllConditionedTolerance = 1e-4;

TEST(Atacom, FastFormAgreesWithTheDenseForm) {
  std::mt19937 rng(2021);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0, worst_fast_ill = 0, worst_dense_ill = 0, largest_cond = 0;
  int ill_conditioned = 0;
  for (int trial = 0; trial < trials(); ++trial) {
    const int n = 2 + trial % 6;                    // 2..7 joints
    const int m = 1 + static_cast<int>(rng() % 24);  // up to 24 rows: often more than joints
    AtacomParams p;
    p.slack = static_cast<SlackFunction>(trial % 3);
    p.tau = trial % 2 ? 1e-3 : 1e-6;
    p.slack_velocity = 1 + 10 * std::abs(u(rng));
    p.lambda_c = 50;
    p.drift_clipping = trial % 4 != 0;
    Eigen::MatrixXd J = tangent::testing::uniformMatrix(rng, m, n);
    if (trial % 7 == 0 && n > 2) J.col(1) = J.col(0);  // a singular arm
    Eigen::VectorXd k(m), psi(m), beta(m);
    for (int i = 0; i < m; ++i) {
      switch (rng() % 4) {
        case 0: k[i] = -0.5 * std::abs(u(rng)); break;        // inside
        case 1: k[i] = -p.tau * (1 + 0.1 * u(rng)); break;    // at the tolerance
        case 2: k[i] = 0.01 * std::abs(u(rng)); break;        // touching or violated
        default: k[i] = -1e-2 * std::abs(u(rng)); break;      // near
      }
      psi[i] = u(rng);
      beta[i] = 1 + 9 * std::abs(u(rng));
    }
    const Eigen::VectorXd v_max = Eigen::VectorXd::Constant(n, 1.0) + 2 * tangent::testing::uniformVector(rng, n).cwiseAbs();
    const Eigen::VectorXd u_rfm = tangent::testing::uniformVector(rng, n);
    AtacomCore core(n, m);
    Eigen::VectorXd ua(n), ut(n);
    core.solve(k, J, psi, v_max, beta, u_rfm, p, ua, ut);
    const Dense d = denseAtacom(k, J, psi, v_max, beta, u_rfm, p);
    const double err = std::max((ua - d.u_aux).norm() / (1 + d.u_aux.norm()),
                                (ut - d.u_tangent).norm() / (1 + d.u_tangent.norm()));
    if (core.sigmaMax() <= 1e5) {
      worst = std::max(worst, err);
      ASSERT_LT(err, 1e-7) << "trial " << trial << " n " << n << " m " << m;
    } else {
      // cond(S) > 1e5: many rows touching at τ = 1e-6. Neither double form keeps 1e-7 here; judge
      // both against the dense form in long double
      ++ill_conditioned;
      const Dense ref = denseAtacom<long double>(k, J, psi, v_max, beta, u_rfm, p);
      auto rel = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).norm() / (1 + b.norm()); };
      const double fast_err = std::max(rel(ua, ref.u_aux), rel(ut, ref.u_tangent));
      const double dense_err = std::max(rel(d.u_aux, ref.u_aux), rel(d.u_tangent, ref.u_tangent));
      worst_fast_ill = std::max(worst_fast_ill, fast_err);
      worst_dense_ill = std::max(worst_dense_ill, dense_err);
      largest_cond = std::max(largest_cond, core.sigmaMax() / core.sigmaMin());
      // 1e-4, not 1e-7: cond(S) up to ~4e6 times eps, squared for u_aux (kIllConditionedTolerance)
      ASSERT_LT(fast_err, kIllConditionedTolerance) << "trial " << trial << " cond(S) " << core.sigmaMax() / core.sigmaMin();
    }
    ASSERT_TRUE(ua.allFinite() && ut.allFinite());
    ASSERT_GE(core.sigmaMin(), 1 - 1e-9);  // M >= I
  }
  std::printf("fast vs dense: worst %.3g over the well-conditioned trials; %d trials with cond(S) > 1e5 (largest %.3g), "
              "worst error against long double: fast %.3g, dense %.3g\n",
              worst, ill_conditioned, largest_cond, worst_fast_ill, worst_dense_ill);
  RecordProperty("worst_relative_error", std::to_string(worst));
}

// The hard cases, each forced in every trial of its kind rather than left to chance: rows exactly
// at the tolerance (k = -τ, the kink of μ = max(-k, τ), and its floating-point neighbours), more
// touching rows than joints, rank-deficient Jacobians, and the real arms' row Jacobians at their
// singular configurations. Same acceptance as above: 1e-7 against the dense form where cond(S) <=
// 1e5, else kIllConditionedTolerance (1e-4, and why) against the dense form in long double.
struct Agreement {
  double worst = 0, worst_ill = 0, worst_fast_vs_ld = 0;
  int trials = 0, ill = 0, dense_off = 0;
};

void compare(const Eigen::VectorXd& k, const Eigen::MatrixXd& J, const Eigen::VectorXd& psi, const Eigen::VectorXd& v_max,
             const Eigen::VectorXd& beta, const Eigen::VectorXd& u_rfm, const AtacomParams& p, Agreement* a,
             const std::string& what) {
  const int n = static_cast<int>(J.cols()), m = static_cast<int>(J.rows());
  AtacomCore core(n, m);
  Eigen::VectorXd ua(n), ut(n);
  core.solve(k, J, psi, v_max, beta, u_rfm, p, ua, ut);
  ASSERT_TRUE(ua.allFinite() && ut.allFinite()) << what;
  ASSERT_GE(core.sigmaMin(), 1 - 1e-9) << what;
  auto rel = [](const Eigen::VectorXd& x, const Eigen::VectorXd& y) { return (x - y).norm() / (1 + y.norm()); };
  ++a->trials;
  if (core.sigmaMax() <= 1e5) {
    const Dense d = denseAtacom(k, J, psi, v_max, beta, u_rfm, p);
    const double err = std::max(rel(ua, d.u_aux), rel(ut, d.u_tangent));
    a->worst = std::max(a->worst, err);
    if (err >= 1e-7) {
      // near cond(S) = 1e5 the dense form itself drifts past 1e-7 (SVD of J_u and the Procrustes
      // step each lose ~cond · eps); accept only when the long-double reference shows that the
      // fast form is within 1e-7 and the dense one is the form that is off
      const Dense ref = denseAtacom<long double>(k, J, psi, v_max, beta, u_rfm, p);
      const double fast_err = std::max(rel(ua, ref.u_aux), rel(ut, ref.u_tangent));
      const double dense_err = std::max(rel(d.u_aux, ref.u_aux), rel(d.u_tangent, ref.u_tangent));
      ++a->dense_off;
      a->worst_fast_vs_ld = std::max(a->worst_fast_vs_ld, fast_err);
      ASSERT_LT(fast_err, 1e-7) << what << ": fast vs dense " << err << ", dense vs long double " << dense_err;
      ASSERT_GT(dense_err, fast_err) << what;
    }
  } else {
    ++a->ill;
    const Dense ref = denseAtacom<long double>(k, J, psi, v_max, beta, u_rfm, p);
    const double err = std::max(rel(ua, ref.u_aux), rel(ut, ref.u_tangent));
    a->worst_ill = std::max(a->worst_ill, err);
    // 1e-4, not 1e-7: beyond cond(S) = 1e5 double precision is limited to cond(S) · eps, and to
    // cond(S)^2 · eps · η for the least-squares u_aux (kIllConditionedTolerance has the numbers)
    ASSERT_LT(err, kIllConditionedTolerance) << what << " cond(S) " << core.sigmaMax() / core.sigmaMin();
  }
}

TEST(Atacom, FastFormAgreesOnRowsAtTheToleranceManyTouchingRowsAndSingularArms) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1, 1);
  Agreement at_tolerance, crowded, rank_deficient, real_singular;
  const int count = std::max(1, trials() / 3);
  auto params = [&](int trial) {
    AtacomParams p;
    p.slack = static_cast<SlackFunction>(trial % 3);
    p.tau = trial % 2 ? 1e-3 : 1e-6;
    p.slack_velocity = 1 + 49 * std::abs(u(rng));
    p.lambda_c = 60;
    p.drift_clipping = trial % 5 != 0;
    return p;
  };
  auto randomVector = [&](int size) { return Eigen::VectorXd(Eigen::VectorXd::NullaryExpr(size, [&] { return u(rng); })); };
  auto randomMatrix = [&](int rows, int cols) {
    return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(rows, cols, [&] { return u(rng); }));
  };
  for (int trial = 0; trial < count; ++trial) {
    const AtacomParams p = params(trial);
    const int n = 2 + trial % 6;
    const Eigen::VectorXd v_max = (Eigen::VectorXd::Ones(n) + 2 * randomVector(n).cwiseAbs()).eval();
    const Eigen::VectorXd u_rfm = randomVector(n);
    // (a) every row exactly at -τ or one ulp either side of it
    {
      const int m = 1 + static_cast<int>(rng() % 12);
      Eigen::VectorXd k(m), beta(m);
      for (int i = 0; i < m; ++i) {
        const double t = -p.tau;
        k[i] = i % 3 == 0 ? t : i % 3 == 1 ? std::nextafter(t, 0.0) : std::nextafter(t, -1.0);
        beta[i] = 1 + 9 * std::abs(u(rng));
      }
      compare(k, randomMatrix(m, n), randomVector(m), v_max, beta, u_rfm, p, &at_tolerance, "at tolerance " + std::to_string(trial));
    }
    // (b) between n + 1 and 3n touching or violated rows, plus a few free ones
    {
      const int touching = n + 1 + static_cast<int>(rng() % (2 * n)), m = touching + static_cast<int>(rng() % 4);
      Eigen::VectorXd k(m), beta = Eigen::VectorXd::Constant(m, 10);
      for (int i = 0; i < m; ++i) k[i] = i < touching ? -p.tau + (p.tau + 0.01) * std::abs(u(rng)) : -0.3 * std::abs(u(rng)) - p.tau;
      compare(k, randomMatrix(m, n), randomVector(m), v_max, beta, u_rfm, p, &crowded, "crowded " + std::to_string(trial));
    }
    // (c) rank-deficient J = (m x r)(r x n), r < n, with touching rows among them
    {
      const int r = 1 + static_cast<int>(rng() % static_cast<unsigned>(n - 1)), m = 2 + static_cast<int>(rng() % 16);
      const Eigen::MatrixXd J = randomMatrix(m, r) * randomMatrix(r, n);
      Eigen::VectorXd k(m), beta = Eigen::VectorXd::Constant(m, 5);
      for (int i = 0; i < m; ++i) k[i] = i % 2 ? -p.tau : -0.05 * std::abs(u(rng));
      compare(k, J, randomVector(m), v_max, beta, u_rfm, p, &rank_deficient, "rank " + std::to_string(r) + " trial " + std::to_string(trial));
    }
  }
  // (d) the real rows at singular arms: iiwa14 straight up (q = 0: joints 1, 3, 5, 7 collinear) and
  // the FR3 with its elbow at the stretched limit, each slightly perturbed, rows set touching at random
  for (const char* name : {"iiwa14", "fr3"}) {
    Robot robot = loadBundled(name);
    const bool iiwa = std::string(name) == "iiwa14";
    // the FR3 with the table plane only: ~50 rows keep the long-double oracle affordable
    ConstraintSet scene;
    if (!iiwa) scene.planes.push_back({"table", Eigen::Vector3d::UnitZ(), 0.0});
    RowSetOptions o = iiwa ? airHockeyRows() : RowSetOptions{};
    if (!iiwa) o.scene_links = *robot.config.scene_links;
    RowSet rows = RowSet::build(robot.model, robot.cover, scene, o).value();
    const int n = rows.dof(), m = rows.rows();
    Eigen::VectorXd q0 = Eigen::VectorXd::Zero(n);
    if (!iiwa) q0[3] = robot.model.limits()[3].upper;  // elbow stretched: joints 2, 4, 6 parallel
    const FilterConfig c = iiwa ? airHockeyPreset(robot.model) : pickPreset(robot.model);
    Eigen::VectorXd k(m), psi(m), beta = Eigen::VectorXd::Constant(m, iiwa ? c.beta_point : c.beta_scene);
    Eigen::MatrixXd J(m, n);
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd q = q0 + (trial % 4 == 0 ? 0.0 : 1e-6) * randomVector(n);
      rows.evaluate(q, k, J, psi);
      for (int i = 0; i < m; ++i) {
        switch (rng() % 4) {
          case 0: k[i] = -c.atacom.tau; break;
          case 1: k[i] = 1e-3 * std::abs(u(rng)); break;
          default: break;  // the row's own value
        }
      }
      compare(k, J, psi, c.v_max, beta, randomVector(n), c.atacom, &real_singular, std::string(name) + " " + std::to_string(trial));
    }
  }
  for (const auto& [label, a] : {std::pair{"rows at tolerance", &at_tolerance}, {"more touching rows than joints", &crowded},
                                 {"rank-deficient J", &rank_deficient}, {"real arms at singularities", &real_singular}}) {
    std::printf("%-31s %4d trials: fast vs dense worst %.3g (cond <= 1e5; %d beyond 1e-7 where the dense form is off, "
                "fast vs long double there %.3g); %d with cond > 1e5, fast vs long double worst %.3g\n",
                label, a->trials, a->worst, a->dense_off, a->worst_fast_vs_ld, a->ill, a->worst_ill);
    EXPECT_GT(a->trials, 0);
  }
  EXPECT_GT(real_singular.trials, 0);
}

TEST(Atacom, FarFromEveryBoundaryTheActionKeepsItsMeaning) {
  // every row far inside: a = 1/τ clipped, so M ~ I and B_q ~ I
  const int n = 7, m = 20;
  AtacomParams p;
  p.tau = 1e-3;
  p.slack_velocity = 50;
  AtacomCore core(n, m);
  const Eigen::VectorXd k = Eigen::VectorXd::Constant(m, -0.5), psi = Eigen::VectorXd::Zero(m),
                        beta = Eigen::VectorXd::Constant(m, 10), v = Eigen::VectorXd::Ones(n);
  std::mt19937 rng(3);
  const Eigen::MatrixXd J = tangent::testing::uniformMatrix(rng, m, n);
  const Eigen::VectorXd u_rfm = tangent::testing::uniformVector(rng, n);
  Eigen::VectorXd ua(n), ut(n);
  core.solve(k, J, psi, v, beta, u_rfm, p, ua, ut);
  EXPECT_LT((ut - u_rfm).norm() / u_rfm.norm(), 1e-3);
  EXPECT_LT(ua.norm(), 1e-12);  // c = 0 and no drift: nothing to correct
}

TEST(Atacom, TouchingRowSlowsMotionIntoTheBoundaryAndViolationPushesBack) {
  // one row k = x0 - 1 <= 0; the policy pushes +x0 and +x1
  const int n = 2, m = 1;
  AtacomParams p;
  p.tau = 1e-3;
  p.slack_velocity = 10;
  p.lambda_c = 60;
  AtacomCore core(n, m);
  Eigen::MatrixXd J(1, 2);
  J << 1, 0;
  Eigen::VectorXd ua(2), ut(2);
  const Eigen::VectorXd beta = Eigen::VectorXd::Constant(1, 10), v = Eigen::VectorXd::Ones(2);
  // at the tolerance the normal speed is limited to about the slack rate a(τ)
  core.solve(Eigen::VectorXd::Constant(1, -p.tau), J, Eigen::VectorXd::Zero(1), v, beta, Eigen::Vector2d(1, 1), p, ua, ut);
  const double a_tau = slackDerivative(p.slack, p.tau, 10, p.tau, p.slack_velocity);
  EXPECT_LE((ua + ut)[0], a_tau * 1.0001);
  EXPECT_NEAR((ua + ut)[1], 1, 1e-6);  // free along the boundary
  // far inside the same push goes through nearly unchanged
  core.solve(Eigen::VectorXd::Constant(1, -0.5), J, Eigen::VectorXd::Zero(1), v, beta, Eigen::Vector2d(1, 1), p, ua, ut);
  EXPECT_GT((ua + ut)[0], 0.99);
  // violated: error correction drives back whatever the policy wants
  core.solve(Eigen::VectorXd::Constant(1, 0.01), J, Eigen::VectorXd::Zero(1), v, beta, Eigen::Vector2d(1, 1), p, ua, ut);
  EXPECT_LT((ua + ut)[0], 0);
}

TEST(Atacom, SaturationKeepsTheBoxAndTheDirection) {
  Eigen::VectorXd out(3);
  double factor = -1;
  EXPECT_EQ(saturate(Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0.5, 0.2, 0), out, &factor), 0);
  EXPECT_TRUE(out.isApprox(Eigen::Vector3d(0.6, 0.2, 0)));
  EXPECT_EQ(factor, 1);
  EXPECT_EQ(saturate(Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(1.0, 2.0, 0), out, &factor), 1);
  EXPECT_LE(out.cwiseAbs().maxCoeff(), 1 + 1e-15);
  EXPECT_NEAR(out[0], 0.5 + 0.5 * 1.0, 1e-15);  // s = 0.5 from the second joint
  EXPECT_EQ(factor, 0.5);
  EXPECT_EQ(saturate(Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(0, 1, 0), out, &factor), 2);
  EXPECT_NEAR(out.cwiseAbs().maxCoeff(), 1, 1e-15);
  EXPECT_NEAR(out[1] / out[0], 0.5, 1e-15);
  EXPECT_EQ(factor, 0.5) << "the uniform factor 1 / |u_aux + t|_inf";
  // u_aux outside the box but pulled back inside by t: nothing to scale
  EXPECT_EQ(saturate(Eigen::Vector3d(1.5, 0, 0), Eigen::Vector3d(-0.8, 0.3, 0), out, &factor), 2);
  EXPECT_EQ(factor, 1);
  EXPECT_TRUE(out.isApprox(Eigen::Vector3d(0.7, 0.3, 0)));
}

// σ_min of the touching rows' H = J_k G against an SVD of those rows, on random problems with
// 0 ... 3n touching rows, rank-deficient ones included; and the count.
TEST(Atacom, TouchingRowsSmallestSingularValueMatchesAnSvd) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(-1, 1);
  int rank_deficient = 0, none = 0, crowded = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int n = 2 + trial % 6, m = 1 + static_cast<int>(rng() % 24);
    AtacomParams p;
    p.tau = trial % 2 ? 1e-3 : 1e-6;
    Eigen::MatrixXd J = Eigen::MatrixXd::NullaryExpr(m, n, [&] { return u(rng); });
    if (trial % 3 == 0) J.col(n - 1) = J.col(0);  // dependent columns: H_t loses rank once m_t >= n
    Eigen::VectorXd k(m);
    const int touching_every = 1 + static_cast<int>(rng() % 4);
    for (int i = 0; i < m; ++i) k[i] = i % touching_every == 0 && trial % 10 != 0 ? -p.tau / 2 : -0.2;
    const Eigen::VectorXd v_max = Eigen::VectorXd::Constant(n, 1.0) + Eigen::VectorXd::NullaryExpr(n, [&] { return std::abs(u(rng)); });
    Eigen::VectorXd ua(n), ut(n);
    AtacomCore core(n, m);
    core.solve(k, J, Eigen::VectorXd::Zero(m), v_max, Eigen::VectorXd::Constant(m, 10), Eigen::VectorXd::Zero(n), p, ua, ut);
    std::vector<int> rows;
    for (int i = 0; i < m; ++i)
      if (k[i] > -p.tau) rows.push_back(i);
    ASSERT_EQ(core.touchingRows(), static_cast<int>(rows.size())) << trial;
    if (rows.empty()) {
      ++none;
      EXPECT_EQ(core.touchingSigmaMin(), std::numeric_limits<double>::infinity());
      continue;
    }
    Eigen::MatrixXd H(rows.size(), n);
    for (std::size_t r = 0; r < rows.size(); ++r) H.row(static_cast<Eigen::Index>(r)) = J.row(rows[r]).cwiseProduct(v_max.transpose());
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(H).singularValues();
    const double expected = sv[std::min<Eigen::Index>(static_cast<Eigen::Index>(rows.size()), n) - 1];
    // from the eigenvalues of H^T H: exact in σ^2 to ~eps σ_max^2
    EXPECT_NEAR(core.touchingSigmaMin() * core.touchingSigmaMin(), expected * expected, 1e-12 * sv[0] * sv[0])
        << "trial " << trial << " touching " << rows.size() << " n " << n;
    rank_deficient += expected < 1e-9 * sv[0];
    crowded += static_cast<int>(rows.size()) > n;
  }
  EXPECT_GT(rank_deficient, 20);
  EXPECT_GT(none, 20);
  EXPECT_GT(crowded, 20);
}

// The core keeps its buffers behind a pointer: a copy must be independent of the original.
TEST(Atacom, CopiesAreIndependent) {
  const int n = 4, m = 6;
  AtacomParams p;
  std::mt19937 rng(4);
  const Eigen::MatrixXd J = tangent::testing::uniformMatrix(rng, m, n);
  const Eigen::VectorXd beta = Eigen::VectorXd::Constant(m, 10), v = Eigen::VectorXd::Ones(n),
                        u_rfm = tangent::testing::uniformVector(rng, n);
  Eigen::VectorXd k = Eigen::VectorXd::Constant(m, -0.5), ua(n), ut(n), ua2(n), ut2(n);
  k[0] = 0.001;
  AtacomCore a(n, m);
  a.solve(k, J, Eigen::VectorXd::Zero(m), v, beta, u_rfm, p, ua, ut);
  AtacomCore b = a;
  EXPECT_EQ(b.touchingRows(), 1);
  EXPECT_EQ(b.sigmaMin(), a.sigmaMin());
  k[0] = -0.5;
  b.solve(k, J, Eigen::VectorXd::Zero(m), v, beta, u_rfm, p, ua2, ut2);
  EXPECT_EQ(b.touchingRows(), 0);
  EXPECT_EQ(a.touchingRows(), 1) << "solving the copy left the original alone";
  AtacomCore c(1, 1);
  c = std::move(b);
  EXPECT_EQ(c.dof(), n);
  k[0] = 0.001;
  c.solve(k, J, Eigen::VectorXd::Zero(m), v, beta, u_rfm, p, ua2, ut2);
  EXPECT_EQ(ua2, ua);
  EXPECT_EQ(ut2, ut);
}

}  // namespace
}  // namespace tangent::constraints
