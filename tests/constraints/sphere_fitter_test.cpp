#include "tangent/constraints/sphere_fitter.hpp"

#include <gtest/gtest.h>

#include "../common/real_robots.hpp"

#include <random>

namespace tangent::constraints {
namespace {

using tangent::testing::shared;
using tangent::testing::Target;
using tangent::testing::targets;

// brute force: the smallest ball through 2, 3 or 4 of the points that contains them all
double bruteForceMebRadius(const std::vector<Eigen::Vector3d>& p) {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = p.size();
  auto consider = [&](const Eigen::Vector3d& c) {
    double r = 0;
    for (const auto& x : p) r = std::max(r, (x - c).norm());
    best = std::min(best, r);
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      consider((p[i] + p[j]) / 2);
      for (std::size_t k = j + 1; k < n; ++k) {
        // circumcentre of the triangle in its plane
        const Eigen::Vector3d a = p[j] - p[i], b = p[k] - p[i], axb = a.cross(b);
        if (axb.squaredNorm() < 1e-20) continue;
        consider(p[i] + (b.squaredNorm() * axb.cross(a) + a.squaredNorm() * b.cross(axb)) / (2 * axb.squaredNorm()));
        for (std::size_t l = k + 1; l < n; ++l) {
          Eigen::Matrix3d A;
          A.row(0) = p[j] - p[i];
          A.row(1) = p[k] - p[i];
          A.row(2) = p[l] - p[i];
          if (std::abs(A.determinant()) < 1e-15) continue;
          const Eigen::Vector3d rhs(A.row(0).squaredNorm() / 2, A.row(1).squaredNorm() / 2, A.row(2).squaredNorm() / 2);
          consider(p[i] + A.inverse() * rhs);
        }
      }
    }
  return best;
}

TEST(MinimumEnclosingBall, MatchesBruteForceOnRandomAndDegenerateSets) {
  std::mt19937 rng(8);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 10;
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d v(g(rng), g(rng), g(rng));
      if (trial % 5 == 1) v.z() = 0;           // coplanar
      if (trial % 5 == 2) v = v.x() * Eigen::Vector3d(1, 2, 3);  // collinear
      if (trial % 5 == 3 && i > 0) v = pts[0];  // duplicates
      pts.push_back(v);
    }
    const Sphere s = minimumEnclosingBall(pts);
    for (const auto& p : pts) EXPECT_LE((p - s.center_link_m).norm(), s.radius_m);  // never misses a point
    EXPECT_NEAR(s.radius_m, trial % 5 == 3 ? 0.0 : bruteForceMebRadius(pts), 1e-9) << "trial " << trial;
  }
}

TEST(SphereFitter, UnionVolumeOfOneSphereIsNearTheFormula) {
  const double v = unionVolume({{Eigen::Vector3d(0.1, 0.2, 0.3), 0.05}}, 0.001);
  EXPECT_NEAR(v, 4.0 / 3 * M_PI * 1.25e-4, 0.01 * 4.0 / 3 * M_PI * 1.25e-4);
  // two identical spheres are one in the union
  EXPECT_NEAR(unionVolume({{Eigen::Vector3d::Zero(), 0.05}, {Eigen::Vector3d::Zero(), 0.05}}, 0.001),
              unionVolume({{Eigen::Vector3d::Zero(), 0.05}}, 0.001), 1e-12);
}


TEST(SphereFitter, ScoresDrakesHandMadeSetAndFindsItsGaps) {
  // the reference of the issue: Drake's 46-sphere iiwa14 set leaves gaps above 10 cm on link 1
  // at an excess ratio of about 1.65; the checker must see both
  const Target iiwa = targets()[1];
  const auto model = RobotModel::loadUrdf(iiwa.urdf, "", iiwa.tip, iiwa.packages);
  ASSERT_TRUE(model.ok());
  const auto drake = coverFromUrdfSpheres(shared("robots/iiwa14/iiwa_description/urdf/iiwa14_spheres_dense_collision.urdf"));
  ASSERT_TRUE(drake.ok()) << drake.message();
  EXPECT_EQ(drake->sphereCount(), 46u);
  const auto scored = scoreCover(*model, *drake, SphereFitOptions{});
  ASSERT_TRUE(scored.ok()) << scored.message();
  double uv = 0, mv = 0;
  for (const auto& s : *scored) {
    uv += s.union_volume_m3;
    mv += s.mesh_volume_m3;
    if (s.link == "iiwa_link_1") {
      EXPECT_LT(s.coverage, 0.6);
      EXPECT_GT(s.max_gap_m, 0.1);
    }
  }
  EXPECT_NEAR(uv / mv, 1.65, 0.03);
}

TEST(SphereFitter, MissingCollisionMeshIsAnErrorNamingLinkAndPath) {
  // FR3 without the package mapping: the meshes cannot be found
  const auto model = RobotModel::loadUrdf(shared("robots/fr3/resources/fr3/fr3.urdf"), "", "fr3_hand_tcp");
  ASSERT_TRUE(model.ok());
  SphereFitOptions options;
  options.links = {"fr3_link3"};
  const auto fit = fitRobot(*model, options);
  ASSERT_FALSE(fit.ok());
  EXPECT_EQ(fit.errors()[0].key, "link fr3_link3");
  EXPECT_NE(fit.errors()[0].file.find("package://franka_description/meshes/robot_arms/fr3/collision/link3.stl"),
            std::string::npos);
}

TEST(SphereFitter, UnknownLinkAndTooSmallBudgetAreRefused) {
  const auto model = RobotModel::loadUrdf(shared("robots/fr3/resources/fr3/fr3.urdf"), "", "fr3_hand_tcp",
                                          {{"franka_description", shared("robots/fr3/resources/fr3")}});
  ASSERT_TRUE(model.ok());
  SphereFitOptions options;
  options.links = {"fr3_link9"};
  EXPECT_FALSE(fitRobot(*model, options).ok());
  options.links = {"fr3_link1", "fr3_link2"};
  options.max_spheres_total = 1;
  const auto fit = fitRobot(*model, options);
  ASSERT_FALSE(fit.ok());
  EXPECT_EQ(fit.errors()[0].key, "--max-spheres");
}

}  // namespace
}  // namespace tangent::constraints
