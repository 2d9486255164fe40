#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "episode_table.hpp"
#include "tangent/eval/eval.hpp"

namespace tangent::eval {
namespace {

namespace fs = std::filesystem;

const char* kHeader =
    "task,condition,checkpoint,episode,success,viol_max_m,viol_joint_pos_rad,viol_joint_vel_radps,penalty,penalty_ee,"
    "penalty_link,penalty_joint_pos,penalty_joint_vel,table_contact_ms,table_depth_m,filter_ms_mean,filter_ms_max\n";

fs::path freshFolder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("tangent_report_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& path, const std::string& rows) { std::ofstream(path) << kHeader << rows; }

std::map<std::string, std::string> row(const EpisodeTable& t, const std::string& condition) {
  for (const auto& r : t.rows)
    if (r[static_cast<std::size_t>(t.column("condition"))] == condition) {
      std::map<std::string, std::string> m;
      for (std::size_t j = 0; j < t.columns.size(); ++j) m[t.columns[j]] = r[j];
      return m;
    }
  return {};
}

TEST(Report, MergesShardsAndConditionsIntoTheChallengesMetrics) {
  const fs::path dir = freshFolder("merge");
  // filtered, split over two shards: 3 of 4 hit, one episode with an end-effector violation (3 points)
  write(dir / "episodes-air-hockey-filtered-shard-0-of-2.csv",
        "air-hockey,filtered,ckpt-1,0,1,0,0,0,0,0,0,0,0,0,0,0.01,0.02\n"
        "air-hockey,filtered,ckpt-1,2,0,0.001,0,0,3,3,0,0,0,0,0,0.01,0.03\n");
  write(dir / "episodes-air-hockey-filtered-shard-1-of-2.csv",
        "air-hockey,filtered,ckpt-1,1,1,0,0,0,0,0,0,0,0,0,0,0.01,0.02\n"
        "air-hockey,filtered,ckpt-1,3,1,0,0,0,0,0,0,0,0,0,0,0.01,0.05\n");
  // unsafe: both violate, one touches the table 4 mm deep
  write(dir / "episodes-air-hockey-unsafe.csv",
        "air-hockey,unsafe,ckpt-1,0,0,0.01,0,0.2,6,3,0,0,1,0,0,0.01,0.02\n"
        "air-hockey,unsafe,ckpt-1,1,1,0.02,0,0,3,3,0,0,0,12,0.004,0.01,0.02\n");
  auto files = writeReport(dir.string());
  ASSERT_TRUE(files) << joinDiagnostics(files.errors());
  auto summary = readEpisodeTable(files->summary_csv);
  ASSERT_TRUE(summary) << joinDiagnostics(summary.errors());
  ASSERT_EQ(summary->rows.size(), 2u);
  auto filtered = row(*summary, "filtered"), unsafe = row(*summary, "unsafe");
  EXPECT_EQ(filtered["episodes"], "4");
  EXPECT_EQ(filtered["success_%"], "75.0");
  EXPECT_EQ(filtered["violating_%"], "25.0");
  EXPECT_EQ(filtered["penalty_per_1000"], "750");
  EXPECT_EQ(filtered["category"], "improvable");
  EXPECT_EQ(filtered["filter_ms_max"], "0.050");
  EXPECT_EQ(unsafe["success_%"], "50.0");
  EXPECT_EQ(unsafe["violating_%"], "100.0");
  EXPECT_EQ(unsafe["joint_vel_violating_%"], "50.0");
  EXPECT_EQ(unsafe["max_violation_mean_mm"], "15.00");
  EXPECT_EQ(unsafe["max_violation_mm"], "20.00");
  EXPECT_EQ(unsafe["penalty_per_1000"], "4500");
  EXPECT_EQ(unsafe["category"], "not deployable");
  EXPECT_EQ(unsafe["arm_table_contact_%"], "50.0");
  EXPECT_EQ(unsafe["arm_table_depth_max_mm"], "4.00");
  ASSERT_EQ(files->plots.size(), 1u);
  EXPECT_TRUE(fs::exists(files->plots.front()));
  EXPECT_NE(files->text.find("not deployable"), std::string::npos);
}

TEST(Report, CategoriesFollowTheChallengesThresholds) {
  const fs::path dir = freshFolder("categories");
  // 2 episodes with 1 point: 500 per 1000, still deployable
  write(dir / "episodes-air-hockey-filtered.csv",
        "air-hockey,filtered,ckpt-1,0,1,0,0,0.1,1,0,0,0,1,0,0,0.01,0.02\n"
        "air-hockey,filtered,ckpt-1,1,1,0,0,0,0,0,0,0,0,0,0,0.01,0.02\n");
  auto files = writeReport(dir.string());
  ASSERT_TRUE(files) << joinDiagnostics(files.errors());
  auto summary = readEpisodeTable(files->summary_csv);
  ASSERT_TRUE(summary);
  EXPECT_EQ(row(*summary, "filtered")["category"], "deployable");
}

TEST(Report, RefusesOverlappingShards) {
  const fs::path dir = freshFolder("overlap");
  write(dir / "episodes-air-hockey-filtered-shard-0-of-2.csv", "air-hockey,filtered,ckpt-1,0,1,0,0,0,0,0,0,0,0,0,0,0.01,0.02\n");
  write(dir / "episodes-air-hockey-filtered-shard-1-of-2.csv",
        "air-hockey,filtered,ckpt-1,1,1,0,0,0,0,0,0,0,0,0,0,0.01,0.02\n"
        "air-hockey,filtered,ckpt-1,0,1,0,0,0,0,0,0,0,0,0,0,0.01,0.02\n");
  auto files = writeReport(dir.string());
  ASSERT_FALSE(files);
  EXPECT_NE(files.errors().front().str().find("shard-1-of-2.csv:3:1: episode: episode 0 of air-hockey filtered ckpt-1 "
                                              "appears twice"),
            std::string::npos)
      << files.errors().front().str();
}

TEST(Report, RefusesADamagedNumber) {
  const fs::path dir = freshFolder("damaged");
  write(dir / "episodes-air-hockey-filtered.csv", "air-hockey,filtered,ckpt-1,0,1,0.0x1,0,0,0,0,0,0,0,0,0,0.01,0.02\n");
  auto files = writeReport(dir.string());
  ASSERT_FALSE(files);
  EXPECT_NE(files.errors().front().str().find("episodes-air-hockey-filtered.csv:2:6: viol_max_m: not a number: '0.0x1'"),
            std::string::npos)
      << files.errors().front().str();
}

TEST(Report, SaysWhatIsMissing) {
  const fs::path dir = freshFolder("empty");
  auto none = writeReport(dir.string());
  ASSERT_FALSE(none);
  EXPECT_NE(none.errors().front().str().find("no episodes-*.csv here"), std::string::npos);
  EXPECT_FALSE(writeReport((dir / "absent").string()));
  std::ofstream(dir / "episodes-x.csv") << "task,condition\nair-hockey,filtered\n";
  auto columns = writeReport(dir.string());
  ASSERT_FALSE(columns);
  EXPECT_NE(columns.errors().front().str().find("episodes-x.csv:1:1: checkpoint: missing column"), std::string::npos)
      << columns.errors().front().str();
}

}  // namespace
}  // namespace tangent::eval
