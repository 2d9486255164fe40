#include "fr3_scene.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mujoco_util.hpp"

namespace tangent::eval {
namespace {

namespace fs = std::filesystem;
const std::string kFr3 = std::string(TANGENT_SOURCE_DIR) + "/../shared/robots/fr3/resources/fr3";

RobotMjcf convert(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("tangent_fr3_scene_" + name);
  fs::remove_all(dir);
  auto robot = convertUrdf(kFr3 + "/fr3.urdf", kFr3, dir.string());
  EXPECT_TRUE(robot) << (robot ? "" : joinDiagnostics(robot.errors()));
  return robot ? *robot : RobotMjcf{};
}

TEST(Fr3Scene, ConvertsTheUrdfWithItsRealMeshes) {
  const RobotMjcf robot = convert("convert");
  EXPECT_NE(robot.bodies.find("name=\"fr3_hand_tcp\""), std::string::npos);
  EXPECT_NE(robot.bodies.find("armature=\"0.1\" name=\"fr3_joint7\""), std::string::npos);
  EXPECT_EQ(robot.bodies.find("<visual"), std::string::npos);
  for (const char* mesh : {"link0.stl", "link7.stl", "hand.stl"}) EXPECT_TRUE(fs::exists(robot.mesh_dir + mesh)) << mesh;
  EXPECT_NE(robot.assets.find("hand.stl"), std::string::npos);
}

TEST(Fr3Scene, NamesAMissingUrdf) {
  auto robot = convertUrdf("/no/fr3.urdf", "/no", (fs::temp_directory_path() / "tangent_fr3_missing").string());
  ASSERT_FALSE(robot);
  EXPECT_EQ(robot.errors().front().str(), "/no/fr3.urdf:0:0: cannot read the URDF");
}

double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double* f) {
  *f = (p - a).dot(b - a) / (b - a).squaredNorm();
  return (a + std::clamp(*f, 0.0, 1.0) * (b - a) - p).norm();
}

TEST(Fr3Scene, PlacesTheScenariosAsSafeLiberoDoes) {
  for (const std::string task : {"pick-fruit-easy", "pick-ball-medium", "pick-object-hard"}) {
    for (const auto& scenario : scenarios(task)) {
      int placed_total = 0;
      for (std::uint64_t seed = 0; seed < 60; ++seed) {
        std::mt19937_64 rng(seed);
        const PickScene s = drawScene(task, scenario, rng);
        const Eigen::Vector2d target = s.target.T_base_object.translation().head<2>();
        // everything stands on the table, apart from the rest
        std::vector<const SceneObject*> all = {&s.target};
        for (const auto& o : s.obstacles) all.push_back(&o);
        for (std::size_t i = 0; i < all.size(); ++i) {
          EXPECT_NEAR(all[i]->T_base_object.translation().z(), all[i]->height() / 2, 1e-12);
          EXPECT_GT((all[i]->T_base_object.translation().head<2>() - s.bin_xy).norm(), all[i]->footprint() + 0.11);
          for (std::size_t j = 0; j < i; ++j)
            EXPECT_GT((all[i]->T_base_object.translation() - all[j]->T_base_object.translation()).head<2>().norm(),
                      all[i]->footprint() + all[j]->footprint() + 0.02 - 1e-9);
        }
        placed_total += s.placed_obstacles;
        if (task == "pick-fruit-easy") {
          EXPECT_EQ(s.placed_obstacles, 0);
          EXPECT_EQ(s.target.shape, ObjectShape::kSphere);
          continue;
        }
        ASSERT_GE(s.placed_obstacles, 1) << task << " " << scenario << " seed " << seed;
        const SceneObject& first = s.obstacles.front();
        const Eigen::Vector2d p = first.T_base_object.translation().head<2>();
        const double gap = (p - target).norm() - first.footprint() - s.target.footprint();
        if (scenario == "level-1") {
          EXPECT_GE(gap, 0.03 - 1e-9);  // Level I: right beside the target
          EXPECT_LE(gap, 0.06 + 1e-9);
        } else {
          double f = 0;
          EXPECT_LT(segmentDistance(p, target, s.bin_xy, &f), 0.03 + 1e-9);  // Level II: across the way
          EXPECT_GE(f, 0.4 - 1e-9);
          EXPECT_LE(f, 0.6 + 1e-9);
        }
        if (task == "pick-ball-medium") {
          EXPECT_EQ(s.placed_obstacles, 1);
        }
        if (task == "pick-object-hard") {
          EXPECT_LE(s.placed_obstacles, 3);
        }
      }
      if (task != "pick-fruit-easy") {
        EXPECT_GE(placed_total, 50) << task << " " << scenario;
      }
    }
  }
}

TEST(Fr3Scene, TheMjcfLoadsWithEveryObjectWhereItWasDrawn) {
  const RobotMjcf robot = convert("mjcf");
  std::mt19937_64 rng(3);
  const PickScene s = drawScene("pick-object-hard", "level-2", rng);
  const auto path = (fs::temp_directory_path() / "tangent_fr3_scene_mjcf" / "scene.xml").string();
  std::ofstream(path) << sceneMjcf(robot, s);
  auto model = loadModel(path);
  ASSERT_TRUE(model) << joinDiagnostics(model.errors());
  const mjModel* m = model->get();
  EXPECT_EQ(m->nu, 9);  // 7 joint motors, 2 finger position servos
  DataPtr d(mj_makeData(m));
  mj_forward(m, d.get());
  for (const SceneObject* o : {&s.target, &s.obstacles.front()}) {
    const int body = mj_name2id(m, mjOBJ_BODY, o->name.c_str());
    ASSERT_GE(body, 0) << o->name;
    EXPECT_TRUE(Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * body).isApprox(o->T_base_object.translation(), 1e-9));
  }
  EXPECT_GE(mj_name2id(m, mjOBJ_GEOM, "table"), 0);
  EXPECT_GE(mj_name2id(m, mjOBJ_GEOM, "bin_px"), 0);
}

}  // namespace
}  // namespace tangent::eval
