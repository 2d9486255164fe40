// Forward kinematics and point Jacobians against orocos-kdl (built here from urdfdom's parse,
// independently of our chain extraction) and against finite differences.
#include "tangent/constraints/kinematics.hpp"

#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <random>
#include <sstream>

#include "../common/jacobian_check.hpp"

namespace tangent::constraints {
namespace {

struct Robot {
  const char* label;
  std::string urdf;
  const char* base;
  const char* tip;
};

std::string shared(const std::string& rel) { return std::string(TANGENT_SOURCE_DIR) + "/../shared/" + rel; }

std::vector<Robot> robots() {
  return {
      {"fr3_shared", shared("robots/fr3/resources/fr3/fr3.urdf"), "base", "fr3_hand_tcp"},
      {"iiwa14_shared", shared("robots/iiwa14/iiwa_description/urdf/iiwa14_mesh_collision.urdf"),
       "base", "iiwa_link_ee"},
      {"fr3_bundled", std::string(TANGENT_SOURCE_DIR) + "/data/robots/fr3/fr3.urdf", "base", "fr3_hand_tcp"},
  };
}

KDL::Frame toKdl(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

// the KDL chain base -> tip, the way kdl_parser builds it; also the link name of every segment
KDL::Chain kdlChain(const Robot& r, std::vector<std::string>* segment_links) {
  std::ifstream in(r.urdf);
  std::stringstream ss;
  ss << in.rdbuf();
  const auto model = urdf::parseURDF(ss.str());
  EXPECT_TRUE(model);
  std::vector<urdf::LinkConstSharedPtr> path;
  for (auto l = model->getLink(r.tip); l->name != r.base; l = l->getParent()) path.insert(path.begin(), l);
  KDL::Chain chain;
  for (const auto& l : path) {
    const auto& j = *l->parent_joint;
    const KDL::Frame F = toKdl(j.parent_to_joint_origin_transform);
    const KDL::Vector axis = F.M * KDL::Vector(j.axis.x, j.axis.y, j.axis.z);
    KDL::Joint kj(j.name, KDL::Joint::Fixed);
    if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS)
      kj = KDL::Joint(j.name, F.p, axis, KDL::Joint::RotAxis);
    if (j.type == urdf::Joint::PRISMATIC) kj = KDL::Joint(j.name, F.p, axis, KDL::Joint::TransAxis);
    chain.addSegment(KDL::Segment(l->name, kj, F));
    segment_links->push_back(l->name);
  }
  return chain;
}

Eigen::VectorXd randomQ(const RobotModel& m, std::mt19937& rng) {
  Eigen::VectorXd q(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    const auto& l = m.limits()[static_cast<std::size_t>(i)];
    q[i] = std::uniform_real_distribution<double>(l.lower, l.upper)(rng);
  }
  return q;
}

class KinematicsVsKdl : public ::testing::TestWithParam<Robot> {};

TEST_P(KinematicsVsKdl, PosesAndJacobiansAgreeTo1e10) {
  const Robot& r = GetParam();
  const auto model = RobotModel::loadUrdf(r.urdf, r.base, r.tip);
  ASSERT_TRUE(model.ok()) << model.message();
  ASSERT_EQ(model->dof(), 7);
  std::vector<std::string> seg_links;
  const KDL::Chain chain = kdlChain(r, &seg_links);
  ASSERT_EQ(chain.getNrOfJoints(), 7u);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  Kinematics kin(*model);
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, 7);
  std::mt19937 rng(11);
  double worst_pose = 0, worst_jac = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::VectorXd q = randomQ(*model, rng);
    kin.update(q);
    KDL::JntArray qk(7);
    for (int i = 0; i < 7; ++i) qk(static_cast<unsigned>(i)) = q[i];
    for (std::size_t s = 0; s < seg_links.size(); ++s) {
      KDL::Frame F;
      ASSERT_GE(fk.JntToCart(qk, F, static_cast<int>(s) + 1), 0);
      const auto& T = kin.T_base_link(model->linkIndex(seg_links[s]));
      for (int a = 0; a < 3; ++a) {
        worst_pose = std::max(worst_pose, std::abs(T.translation()[a] - F.p(a)));
        for (int b = 0; b < 3; ++b) worst_pose = std::max(worst_pose, std::abs(T.linear()(a, b) - F.M(a, b)));
      }
    }
    KDL::Jacobian Jk(7);
    ASSERT_GE(jac.JntToJac(qk, Jk), 0);
    kin.pointJacobian(model->tipLink(), Eigen::Vector3d::Zero(), J);
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 7; ++c) worst_jac = std::max(worst_jac, std::abs(J(a, c) - Jk(a, c)));
  }
  EXPECT_LT(worst_pose, 1e-10);
  EXPECT_LT(worst_jac, 1e-10);
}

INSTANTIATE_TEST_SUITE_P(Robots, KinematicsVsKdl, ::testing::ValuesIn(robots()),
                         [](const ::testing::TestParamInfo<Robot>& p) { return std::string(p.param.label); });

TEST(Kinematics, PointJacobiansOfEveryLinkMatchFiniteDifferences) {
  for (const Robot& r : robots()) {
    const auto model = RobotModel::loadUrdf(r.urdf, r.base, r.tip);
    ASSERT_TRUE(model.ok()) << model.message();
    Kinematics kin(*model);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = randomQ(*model, rng);
      for (int link = 0; link < static_cast<int>(model->links().size()); ++link) {
        const Eigen::Vector3d p(u(rng), u(rng), u(rng));
        kin.update(q);
        Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, model->dof());
        kin.pointJacobian(link, p, J);
        Kinematics probe(*model);
        auto f = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
          probe.update(x);
          return probe.pointInBase(link, p);
        };
        EXPECT_TRUE(tangent::testing::jacobianMatchesFiniteDifferences(f, J, q, 1e-6, 1e-7))
            << r.label << " link " << model->links()[static_cast<std::size_t>(link)].name;
      }
    }
  }
}

TEST(Kinematics, FixedSizeBuffersWhenTheJointCountIsKnown) {
  // callers that know n = 7 use fixed-size 3x7 Jacobians (no heap, vectorised); same numbers
  const auto model = RobotModel::loadUrdf(robots()[1].urdf, "base", "iiwa_link_ee");
  ASSERT_TRUE(model.ok());
  Kinematics kin(*model);
  Eigen::Matrix<double, 7, 1> q;
  q << 0.1, -0.4, 0.3, -1.2, 0.5, 0.9, -0.2;
  kin.update(q);
  Eigen::Matrix<double, 3, 7> J_fixed;
  Eigen::Matrix<double, 3, Eigen::Dynamic> J_dynamic(3, 7);
  const Eigen::Vector3d p(0.01, 0.02, 0.05);
  kin.pointJacobian(model->tipLink(), p, J_fixed);
  kin.pointJacobian(model->tipLink(), p, J_dynamic);
  EXPECT_EQ(J_fixed, J_dynamic);
}

TEST(Kinematics, FingersRideOnHeldJoints) {
  const auto model = RobotModel::loadUrdf(robots()[0].urdf, "base", "fr3_hand_tcp", {},
                                          {{"fr3_finger_joint1", 0.03}, {"fr3_finger_joint2", 0.03}});
  ASSERT_TRUE(model.ok()) << model.message();
  Kinematics kin(*model);
  kin.update(Eigen::VectorXd::Zero(7));
  const auto& hand = kin.T_base_link(model->linkIndex("fr3_hand"));
  const auto& left = kin.T_base_link(model->linkIndex("fr3_leftfinger"));
  const auto& right = kin.T_base_link(model->linkIndex("fr3_rightfinger"));
  // both fingers open 3 cm to either side of the hand's y axis
  EXPECT_NEAR((hand.inverse() * left).translation().y(), 0.03, 1e-12);
  EXPECT_NEAR((hand.inverse() * right).translation().y(), -0.03, 1e-12);
  // fingers are not controlled: their points do not move with q beyond the arm's motion
  EXPECT_EQ(model->dof(), 7);
}

}  // namespace
}  // namespace tangent::constraints
