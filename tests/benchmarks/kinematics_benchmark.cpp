// FK of every link plus the positional Jacobian of every sphere of the bundled covers, per call.
// Baseline in the same run: orocos-kdl's FK + Jacobian of the tip frame only (one point).
// Run: ./build/tests/benchmarks/kinematics_benchmark --benchmark_repetitions=20
//      --benchmark_report_aggregates_only=true   (median and max are reported)
#include <benchmark/benchmark.h>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <random>
#include <sstream>

#include "tangent/constraints/kinematics.hpp"
#include "tangent/constraints/robot_config.hpp"
#include "tangent/constraints/sphere_cover.hpp"

namespace {

using namespace tangent::constraints;

struct Setup {
  RobotModel model;
  SphereCover cover;
  std::vector<std::pair<int, Eigen::Vector3d>> points;  // (link, centre) of every sphere
  std::vector<Eigen::VectorXd> qs;                       // frozen random configurations
};

const Setup& setup(const std::string& robot) {
  static std::map<std::string, Setup> cache;
  auto it = cache.find(robot);
  if (it != cache.end()) return it->second;
  const std::string dir = std::string(TANGENT_SOURCE_DIR) + "/data/robots/" + robot + "/";
  auto config = readRobotConfig(dir + robot + ".yaml");
  auto model = RobotModel::load(config.value());
  auto cover = readSphereCover(config->resolve(config->spheres));
  Setup s{std::move(model).value(), std::move(cover).value(), {}, {}};
  for (const auto& l : s.cover.links)
    for (const auto& sp : l.spheres) s.points.emplace_back(s.model.linkIndex(l.link), sp.center_link_m);
  std::mt19937 rng(42);
  for (int i = 0; i < 256; ++i) {
    Eigen::VectorXd q(s.model.dof());
    for (int j = 0; j < q.size(); ++j) {
      const auto& lim = s.model.limits()[static_cast<std::size_t>(j)];
      q[j] = std::uniform_real_distribution<double>(lim.lower, lim.upper)(rng);
    }
    s.qs.push_back(q);
  }
  return cache.emplace(robot, std::move(s)).first->second;
}

void BM_FkAndSphereJacobians(benchmark::State& state, const std::string& robot) {
  const Setup& s = setup(robot);
  Kinematics kin(s.model);
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> J(s.points.size(), Eigen::Matrix<double, 3, Eigen::Dynamic>(3, s.model.dof()));
  std::vector<Eigen::Vector3d> centres(s.points.size());
  std::size_t i = 0;
  for (auto _ : state) {
    kin.update(s.qs[i++ % s.qs.size()]);
    for (std::size_t p = 0; p < s.points.size(); ++p) {
      centres[p] = kin.pointInBase(s.points[p].first, s.points[p].second);
      kin.pointJacobian(s.points[p].first, s.points[p].second, J[p]);
    }
    benchmark::DoNotOptimize(J.data());
    benchmark::DoNotOptimize(centres.data());
  }
  state.counters["spheres"] = static_cast<double>(s.points.size());
}

void BM_KdlTipOnly(benchmark::State& state, const std::string& robot) {
  const Setup& s = setup(robot);
  std::ifstream in(s.model.urdfPath());
  std::stringstream ss;
  ss << in.rdbuf();
  const auto urdf = urdf::parseURDF(ss.str());
  KDL::Chain chain;
  std::vector<urdf::LinkConstSharedPtr> path;
  const std::string tip = s.model.links()[static_cast<std::size_t>(s.model.tipLink())].name;
  for (auto l = urdf->getLink(tip); l->getParent(); l = l->getParent()) path.insert(path.begin(), l);
  for (const auto& l : path) {
    const auto& j = *l->parent_joint;
    const auto& o = j.parent_to_joint_origin_transform;
    const KDL::Frame F(KDL::Rotation::Quaternion(o.rotation.x, o.rotation.y, o.rotation.z, o.rotation.w),
                       KDL::Vector(o.position.x, o.position.y, o.position.z));
    KDL::Joint kj(j.name, KDL::Joint::Fixed);
    if (j.type == urdf::Joint::REVOLUTE) kj = KDL::Joint(j.name, F.p, F.M * KDL::Vector(j.axis.x, j.axis.y, j.axis.z), KDL::Joint::RotAxis);
    chain.addSegment(KDL::Segment(l->name, kj, F));
  }
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  KDL::JntArray q(chain.getNrOfJoints());
  KDL::Frame F;
  KDL::Jacobian Jk(chain.getNrOfJoints());
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& x = s.qs[i++ % s.qs.size()];
    for (unsigned j = 0; j < q.rows(); ++j) q(j) = x[static_cast<Eigen::Index>(j)];
    fk.JntToCart(q, F);
    jac.JntToJac(q, Jk);
    benchmark::DoNotOptimize(Jk.data.data());
  }
}

double maxOf(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

}  // namespace

BENCHMARK_CAPTURE(BM_FkAndSphereJacobians, fr3, std::string("fr3"))->ComputeStatistics("max", maxOf);
BENCHMARK_CAPTURE(BM_FkAndSphereJacobians, iiwa14, std::string("iiwa14"))->ComputeStatistics("max", maxOf);
BENCHMARK_CAPTURE(BM_KdlTipOnly, fr3, std::string("fr3"))->ComputeStatistics("max", maxOf);
BENCHMARK_CAPTURE(BM_KdlTipOnly, iiwa14, std::string("iiwa14"))->ComputeStatistics("max", maxOf);

BENCHMARK_MAIN();
