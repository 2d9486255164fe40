// Every row type: values and analytic Jacobians against finite differences (the shared helper),
// the box signed distance against a brute-force reference, and the drift of moving boxes.
#include "tangent/constraints/rows.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <set>

#include "../common/jacobian_check.hpp"
#include "tangent/constraints/robot_config.hpp"

namespace tangent::constraints {
namespace {

std::string bundled(const std::string& robot) { return std::string(TANGENT_SOURCE_DIR) + "/data/robots/" + robot + "/"; }

struct Fixture {
  RobotModel model;
  SphereCover cover;
};

Fixture load(const std::string& robot) {
  const auto config = readRobotConfig(bundled(robot) + robot + ".yaml");
  EXPECT_TRUE(config.ok()) << config.message();
  auto model = RobotModel::load(*config);
  auto cover = readSphereCover(config->resolve(config->spheres));
  EXPECT_TRUE(model.ok() && cover.ok());
  return {std::move(model).value(), std::move(cover).value()};
}

ConstraintSet tabletop() {
  ConstraintSet s;
  s.margin_m = 0.02;
  s.workspace = Workspace{Eigen::Vector3d(-0.5, -0.8, -0.1), Eigen::Vector3d(1.0, 0.8, 1.3)};
  s.planes.push_back({"table", Eigen::Vector3d::UnitZ(), 0.0});
  Box b;
  b.name = "crate";
  b.center_m = Eigen::Vector3d(0.5, 0.2, 0.1);
  b.R_base_box = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 0.3, 1).normalized()).toRotationMatrix();
  b.size_m = Eigen::Vector3d(0.2, 0.1, 0.3);
  b.velocity_mps = Eigen::Vector3d(0.1, -0.2, 0.05);
  b.angular_velocity_radps = Eigen::Vector3d(0.3, 0.1, -0.5);
  s.boxes.push_back(b);
  return s;
}

TEST(BoxSignedDistance, MatchesBruteForceInsideAndOutside) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d c(0.1, -0.2, 0.3), size(0.3, 0.2, 0.1);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d x = c + Eigen::Vector3d(u(rng), u(rng), u(rng));
    Eigen::Vector3d grad;
    const double sd = boxSignedDistance(x, c, R, size, &grad);
    // brute force: distance to the nearest point of a dense sampling of the box surface
    const Eigen::Vector3d p = R.transpose() * (x - c);
    const Eigen::Vector3d h = size / 2;
    const bool inside = (p.cwiseAbs().array() <= h.array()).all();
    double best = 1e9;
    const int N = 40;
    for (int f = 0; f < 6; ++f)
      for (int a = 0; a <= N; ++a)
        for (int b = 0; b <= N; ++b) {
          Eigen::Vector3d q;
          const int axis = f / 2;
          q[axis] = f % 2 ? h[axis] : -h[axis];
          q[(axis + 1) % 3] = -h[(axis + 1) % 3] + 2 * h[(axis + 1) % 3] * a / N;
          q[(axis + 2) % 3] = -h[(axis + 2) % 3] + 2 * h[(axis + 2) % 3] * b / N;
          best = std::min(best, (q - p).norm());
        }
    EXPECT_NEAR(std::abs(sd), best, 0.3 * 2 * h.maxCoeff() / N) << i;
    EXPECT_EQ(sd < 0, inside) << i;
    EXPECT_NEAR(grad.norm(), 1, 1e-12);
  }
}

TEST(Rows, EveryRowTypeMatchesFiniteDifferences) {
  for (const char* robot : {"fr3", "iiwa14"}) {
    Fixture f = load(robot);
    RowSetOptions options;
    options.joint_margin_rad = 0.05;
    const std::string a = std::string(robot) == "fr3" ? "fr3_link1" : "iiwa_link_1";
    const std::string b = std::string(robot) == "fr3" ? "fr3_link5" : "iiwa_link_5";
    const std::string ee = std::string(robot) == "fr3" ? "fr3_hand" : "iiwa_link_7";
    options.self_collision_pairs = {{a, b}};
    options.link_points = {{"ee height max", ee, Eigen::Vector3d(0, 0, 0.1), 2, 0.3, true},
                           {"ee x min", ee, Eigen::Vector3d(0, 0, 0.1), 0, 0.2, false}};
    auto rows = RowSet::build(f.model, f.cover, tabletop(), options);
    ASSERT_TRUE(rows.ok()) << rows.message();
    RowSet& rs = rows.value();
    const int m = rs.rows(), n = rs.dof();
    std::set<RowType> seen;
    for (const auto& info : rs.info()) seen.insert(info.type);
    EXPECT_EQ(seen.size(), 6u) << "all six row types";
    std::mt19937 rng(3);
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q(n);
      for (int j = 0; j < n; ++j) {
        const auto& lim = f.model.limits()[static_cast<std::size_t>(j)];
        q[j] = std::uniform_real_distribution<double>(lim.lower + 0.1, lim.upper - 0.1)(rng);
      }
      Eigen::VectorXd k(m), psi(m);
      Eigen::MatrixXd J(m, n);
      rs.evaluate(q, k, J, psi);
      auto fk = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
        Eigen::VectorXd kk(m), pp(m);
        Eigen::MatrixXd JJ(m, n);
        rs.evaluate(x, kk, JJ, pp);
        return kk;
      };
      // box rows have kinks (edges, medial planes) where the gradient jumps; at h = 1e-7 a random
      // configuration straddles one with negligible probability
      const Eigen::MatrixXd Jc = J;
      EXPECT_TRUE(tangent::testing::jacobianMatchesFiniteDifferences(fk, Jc, q, 1e-7, 1e-5)) << robot << " trial " << trial;
      EXPECT_TRUE(k.allFinite() && psi.allFinite());
    }
  }
}

TEST(Rows, MovingBoxDriftIsTheTimeDerivative) {
  Fixture f = load("fr3");
  const ConstraintSet scene = tabletop();
  auto rows = RowSet::build(f.model, f.cover, scene, {});
  ASSERT_TRUE(rows.ok());
  const int m = rows->rows(), n = rows->dof();
  Eigen::VectorXd q(n);
  q << 0, -0.5, 0, -2.0, 0, 1.8, 0.7;
  Eigen::VectorXd k0(m), k1(m), psi(m), unused(m);
  Eigen::MatrixXd J(m, n);
  rows.value().evaluate(q, k0, J, psi);
  // move the box by dt along its velocity and rotate it by ω dt about its centre
  const double dt = 1e-6;
  ConstraintSet moved = scene;
  Box& b = moved.boxes[0];
  b.center_m += dt * b.velocity_mps;
  b.R_base_box = Eigen::AngleAxisd(dt * b.angular_velocity_radps.norm(), b.angular_velocity_radps.normalized()) * b.R_base_box;
  auto rows1 = RowSet::build(f.model, f.cover, moved, {});
  rows1.value().evaluate(q, k1, J, unused);
  for (int i = 0; i < m; ++i) {
    if (rows->type(i) != RowType::kBox) continue;
    EXPECT_NEAR((k1[i] - k0[i]) / dt, psi[i], 1e-4) << i;
  }
}

TEST(Rows, BadOptionsAreRefused) {
  Fixture f = load("fr3");
  RowSetOptions o;
  o.scene_links = {"fr3_link42"};
  EXPECT_FALSE(RowSet::build(f.model, f.cover, tabletop(), o).ok());
  o = {};
  o.joint_margin_rad = 5;
  EXPECT_FALSE(RowSet::build(f.model, f.cover, tabletop(), o).ok());
  o = {};
  o.self_collision_pairs = {{"fr3_link1", "nothing"}};
  EXPECT_FALSE(RowSet::build(f.model, f.cover, tabletop(), o).ok());
  // plane margins: a known scene link, finite and >= 0
  o = {};
  o.scene_links = {"fr3_hand"};
  o.plane_margins = {{"fr3_leftfinger", 0.0}};  // not a scene link here
  auto not_scene = RowSet::build(f.model, f.cover, tabletop(), o);
  ASSERT_FALSE(not_scene.ok());
  EXPECT_NE(not_scene.message().find("add it to scene_links"), std::string::npos) << not_scene.message();
  o.plane_margins = {{"fr3_hand", -0.01}};
  EXPECT_FALSE(RowSet::build(f.model, f.cover, tabletop(), o).ok());
  o.plane_margins = {{"fr3_hand", std::nan("")}};
  EXPECT_FALSE(RowSet::build(f.model, f.cover, tabletop(), o).ok());
  o.plane_margins = {{"fr3_nothing", 0.0}};
  EXPECT_FALSE(RowSet::build(f.model, f.cover, tabletop(), o).ok());
}

// A link's plane margin replaces the set's margin in its plane rows and nowhere else: the same
// values shifted by exactly the difference there, every other row (workspace, boxes, other links'
// planes) and every Jacobian unchanged.
TEST(Rows, PlaneMarginsChangeOnlyThatLinksPlaneRows) {
  Fixture f = load("fr3");
  RowSetOptions plain;
  plain.scene_links = {"fr3_hand", "fr3_leftfinger", "fr3_rightfinger"};
  RowSetOptions fingers = plain;
  fingers.plane_margins = {{"fr3_leftfinger", 0.005}, {"fr3_rightfinger", 0.0}};
  auto a = RowSet::build(f.model, f.cover, tabletop(), plain).value();
  auto b = RowSet::build(f.model, f.cover, tabletop(), fingers).value();
  ASSERT_EQ(a.rows(), b.rows());
  Eigen::VectorXd q(7);
  q << 0.1, 0.6, -0.1, -1.9, 0.05, 2.4, 0.7;
  Eigen::VectorXd ka(a.rows()), kb(b.rows()), pa(a.rows()), pb(b.rows());
  Eigen::MatrixXd Ja(a.rows(), 7), Jb(b.rows(), 7);
  a.evaluate(q, ka, Ja, pa);
  b.evaluate(q, kb, Jb, pb);
  EXPECT_EQ(Ja, Jb);
  EXPECT_EQ(pa, pb);
  int shifted = 0;
  for (int r = 0; r < a.rows(); ++r) {
    const RowInfo& info = a.info()[static_cast<std::size_t>(r)];
    const std::string link = info.link >= 0 ? a.linkName(info.link) : "";
    double expected = ka[r];
    if (info.type == RowType::kPlane && link == "fr3_leftfinger") expected = ka[r] - (0.02 - 0.005);
    if (info.type == RowType::kPlane && link == "fr3_rightfinger") expected = ka[r] - 0.02;
    shifted += expected != ka[r];
    EXPECT_NEAR(kb[r], expected, 1e-15) << a.describe(r);
  }
  EXPECT_EQ(shifted, 6);  // three spheres on each finger, one table
}

}  // namespace
}  // namespace tangent::constraints

namespace tangent::constraints {
namespace {

LiveBox liveCrate() {
  const Box b = tabletop().boxes[0];
  LiveBox l;
  l.active = true;
  l.id = 7;
  l.center_m = b.center_m;
  l.R_base_box = b.R_base_box;
  l.size_m = b.size_m;
  l.velocity_mps = b.velocity_mps;
  l.angular_velocity_radps = b.angular_velocity_radps;
  return l;
}

struct LiveRowsFixture {
  Fixture f = load("fr3");
  ConstraintSet scene = tabletop();  // with one file box, "crate"
  RowSet rows = [this] {
    RowSetOptions o;
    o.live_boxes = 3;
    return RowSet::build(f.model, f.cover, scene, o).value();
  }();
  Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.2, -0.3, 0.1, -2.1, 0.1, 1.9, 0.6).finished();
  int live_begin() const {
    for (int i = 0; i < rows.rows(); ++i)
      if (rows.info()[static_cast<std::size_t>(i)].slot >= 0) return i;
    return -1;
  }
  int per_box() const {
    int count = 0;
    for (const auto& info : rows.info()) count += info.slot == 0;
    return count;
  }
};

TEST(LiveRows, EmptySlotsAreOffAndLeaveTheOtherRowsAsTheyWere) {
  LiveRowsFixture s;
  auto plain = RowSet::build(s.f.model, s.f.cover, s.scene, {});
  ASSERT_TRUE(plain.ok());
  const int m = s.rows.rows(), m0 = plain->rows(), n = s.rows.dof();
  ASSERT_EQ(m, m0 + 3 * s.per_box());
  Eigen::VectorXd k(m), psi(m), k0(m0), psi0(m0);
  Eigen::MatrixXd J(m, n), J0(m0, n);
  s.rows.evaluate(s.q, k, J, psi);
  plain->evaluate(s.q, k0, J0, psi0);
  const int b = s.live_begin(), e = b + 3 * s.per_box();
  for (int i = 0, i0 = 0; i < m; ++i) {
    if (i >= b && i < e) {
      EXPECT_EQ(k[i], kOffRow);
      EXPECT_EQ(J.row(i).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ(psi[i], 0.0);
      continue;
    }
    EXPECT_EQ(k[i], k0[i0]) << i;
    EXPECT_EQ(J.row(i), J0.row(i0)) << i;
    EXPECT_EQ(psi[i], psi0[i0]) << i;
    ++i0;
  }
  EXPECT_EQ(s.rows.describe(b).rfind("box (live slot 0, empty): fr3_", 0), 0u) << s.rows.describe(b);
}

TEST(LiveRows, AnActiveSlotIsTheSameRowsAsTheFileBox) {
  LiveRowsFixture s;
  std::vector<LiveBox> boxes(3);
  boxes[1] = liveCrate();
  ASSERT_EQ(s.rows.setLiveBoxes(boxes), SnapshotProblem::kOk);
  const int m = s.rows.rows(), n = s.rows.dof();
  Eigen::VectorXd k(m), psi(m);
  Eigen::MatrixXd J(m, n);
  s.rows.evaluate(s.q, k, J, psi);
  int file_row = -1;
  for (int i = 0; i < m; ++i)
    if (s.rows.type(i) == RowType::kBox && s.rows.info()[static_cast<std::size_t>(i)].slot < 0) {
      file_row = i;
      break;
    }
  ASSERT_GE(file_row, 0);
  const int live_row = s.live_begin() + s.per_box();  // slot 1
  for (int r = 0; r < s.per_box(); ++r) {
    EXPECT_DOUBLE_EQ(k[live_row + r], k[file_row + r]) << r;
    EXPECT_TRUE(J.row(live_row + r).isApprox(J.row(file_row + r), 1e-14) || J.row(file_row + r).norm() == 0) << r;
    EXPECT_DOUBLE_EQ(psi[live_row + r], psi[file_row + r]) << r;
  }
  EXPECT_EQ(s.rows.describe(live_row).rfind("box id 7 (live slot 1): ", 0), 0u) << s.rows.describe(live_row);
}

TEST(LiveRows, JacobianAndDriftOfExtrapolatedBoxesMatchFiniteDifferences) {
  LiveRowsFixture s;
  std::vector<LiveBox> boxes(3);
  boxes[0] = liveCrate();
  boxes[2] = liveCrate();
  boxes[2].center_m += Eigen::Vector3d(0.1, -0.35, 0.25);
  boxes[2].velocity_mps = Eigen::Vector3d(-0.3, 0.2, 0.0);
  ASSERT_EQ(s.rows.setLiveBoxes(boxes), SnapshotProblem::kOk);
  const int m = s.rows.rows(), n = s.rows.dof();
  auto at = [&](double t, const Eigen::VectorXd& q, Eigen::VectorXd* psi = nullptr) {
    LiveTiming timing;
    timing.extrapolate_s = t;
    s.rows.setLiveTiming(timing);
    Eigen::VectorXd k(m), p(m);
    Eigen::MatrixXd J(m, n);
    s.rows.evaluate(q, k, J, p);
    if (psi) *psi = p;
    return std::pair{k, Eigen::MatrixXd(J)};
  };
  for (double t : {0.0, 0.04, 0.09}) {
    Eigen::VectorXd psi;
    const auto [k, J] = at(t, s.q, &psi);
    EXPECT_TRUE(tangent::testing::jacobianMatchesFiniteDifferences([&](const Eigen::VectorXd& x) { return at(t, x).first; },
                                                                   J, s.q, 1e-7, 1e-5))
        << t;
    // ψ is the time derivative of k as the extrapolated box moves
    const double h = 1e-6;
    const Eigen::VectorXd dk = (at(t + h, s.q).first - at(t - h, s.q).first) / (2 * h);
    for (int i = s.live_begin(); i < s.live_begin() + 3 * s.per_box(); ++i) EXPECT_NEAR(dk[i], psi[i], 1e-5) << t << " " << i;
  }
}

TEST(LiveRows, InflationGrowsEveryLiveClearanceAndItsRateIsTheDrift) {
  LiveRowsFixture s;
  std::vector<LiveBox> boxes(3);
  boxes[0] = liveCrate();
  ASSERT_EQ(s.rows.setLiveBoxes(boxes), SnapshotProblem::kOk);
  const int m = s.rows.rows(), n = s.rows.dof();
  Eigen::VectorXd k0(m), psi0(m), k1(m), psi1(m);
  Eigen::MatrixXd J0(m, n), J1(m, n);
  s.rows.evaluate(s.q, k0, J0, psi0);
  s.rows.setLiveTiming({0.0, 0.03, 0.5, false});
  s.rows.evaluate(s.q, k1, J1, psi1);
  for (int i = s.live_begin(); i < s.live_begin() + s.per_box(); ++i) {
    EXPECT_NEAR(k1[i] - k0[i], 0.03, 1e-15) << i;
    EXPECT_EQ(psi1[i], 0.5) << i;  // the box's own motion left out: its pose is held
    EXPECT_EQ(J1.row(i), J0.row(i));
  }
  for (int i = 0; i < s.live_begin(); ++i) EXPECT_EQ(k1[i], k0[i]) << "file rows do not inflate";
}

TEST(LiveRows, ABadBoxIsRefusedAndChangesNothing) {
  LiveRowsFixture s;
  std::vector<LiveBox> good(3);
  good[0] = liveCrate();
  ASSERT_EQ(s.rows.setLiveBoxes(good), SnapshotProblem::kOk);
  struct Case {
    const char* what;
    std::function<void(std::vector<LiveBox>&)> spoil;
    SnapshotProblem expected;
  };
  const std::vector<Case> cases = {
      {"NaN centre", [](auto& b) { b[1] = liveCrate(); b[1].center_m.x() = std::nan(""); }, SnapshotProblem::kNotFinite},
      {"inf velocity", [](auto& b) { b[2] = liveCrate(); b[2].velocity_mps.z() = INFINITY; }, SnapshotProblem::kNotFinite},
      {"negative size", [](auto& b) { b[0].size_m.y() = -0.01; }, SnapshotProblem::kNegativeSize},
      {"mirrored R", [](auto& b) { b[0].R_base_box.col(2) *= -1; }, SnapshotProblem::kNotARotation},
      {"skewed R", [](auto& b) { b[0].R_base_box(0, 1) += 1e-3; }, SnapshotProblem::kNotARotation},
      {"too few", [](auto& b) { b.pop_back(); }, SnapshotProblem::kCapacity},
      {"too many", [](auto& b) { b.emplace_back(); }, SnapshotProblem::kCapacity},
  };
  for (const auto& c : cases) {
    std::vector<LiveBox> bad = good;
    c.spoil(bad);
    int slot = -1;
    EXPECT_EQ(s.rows.setLiveBoxes(bad, &slot), c.expected) << c.what;
    EXPECT_TRUE(s.rows.liveBox(0).active && s.rows.liveBox(0).center_m == good[0].center_m) << c.what;
    EXPECT_FALSE(s.rows.liveBox(1).active || s.rows.liveBox(2).active) << c.what;
  }
  // an inactive slot may hold anything: it is never evaluated
  std::vector<LiveBox> ignored = good;
  ignored[1].center_m.setConstant(std::nan(""));
  EXPECT_EQ(s.rows.setLiveBoxes(ignored), SnapshotProblem::kOk);
}

}  // namespace
}  // namespace tangent::constraints
