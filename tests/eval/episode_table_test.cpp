#include "episode_table.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace tangent::eval {
namespace {

std::string tempFile(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("tangent_episode_table_" + name);
  std::ofstream(path) << text;
  return path.string();
}

TEST(EpisodeTable, RoundTripsThroughCsv) {
  RowBuilder a, b;
  a.add("task", std::string("air-hockey")).add("episode", 3).add("success", true).add("viol", 0.00125);
  b.add("task", std::string("air-hockey")).add("episode", 4).add("success", false).add("viol", 0.0);
  EpisodeTable table;
  table.columns = a.columns();
  table.rows = {a.values(), b.values()};
  const std::string csv = toCsv(table);
  EXPECT_EQ(csv, "task,episode,success,viol\nair-hockey,3,1,0.00125\nair-hockey,4,0,0\n");
  auto back = readEpisodeTable(tempFile("roundtrip.csv", csv));
  ASSERT_TRUE(back) << joinDiagnostics(back.errors());
  EXPECT_EQ(back->columns, table.columns);
  EXPECT_EQ(back->rows, table.rows);
  EXPECT_EQ(back->column("success"), 2);
  EXPECT_EQ(back->column("nope"), -1);
}

TEST(EpisodeTable, ReportsTheLineOfARaggedRow) {
  const std::string path = tempFile("ragged.csv", "a,b,c\n1,2,3\n1,2\n");
  auto table = readEpisodeTable(path);
  ASSERT_FALSE(table);
  EXPECT_EQ(table.errors().front().str(), path + ":3:1: has 2 cells, the header 3");
}

TEST(EpisodeTable, RefusesEmptyAndMissingFiles) {
  EXPECT_FALSE(readEpisodeTable(tempFile("empty.csv", "")));
  auto missing = readEpisodeTable("/no/such/episodes.csv");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.errors().front().str().find("/no/such/episodes.csv"), std::string::npos);
}

TEST(EpisodeTable, KeepsAnEmptyLastCell) {
  auto table = readEpisodeTable(tempFile("trailing.csv", "a,b\n1,\r\n"));
  ASSERT_TRUE(table) << joinDiagnostics(table.errors());
  ASSERT_EQ(table->rows.size(), 1u);
  EXPECT_EQ(table->rows[0], (std::vector<std::string>{"1", ""}));
}

TEST(EpisodeTable, WriteRunNamesShardsAndTrajectories) {
  const auto dir = std::filesystem::temp_directory_path() / "tangent_write_run";
  std::filesystem::remove_all(dir);
  EpisodeResult a, b;
  a.row.add("episode", 0);
  a.trajectory = "0,1\n";
  a.label = episodeLabel("ckpt-1", 0);
  b.row.add("episode", 2);
  auto path = writeRun(dir.string(), "air-hockey", "unsafe", 0, 2, {a, b}, "t,x\n");
  ASSERT_TRUE(path) << joinDiagnostics(path.errors());
  EXPECT_EQ(std::filesystem::path(*path).filename(), "episodes-air-hockey-unsafe-shard-0-of-2.csv");
  auto table = readEpisodeTable(*path);
  ASSERT_TRUE(table);
  EXPECT_EQ(table->rows.size(), 2u);
  auto traj = readEpisodeTable((dir / "trajectories" / "air-hockey-unsafe-ckpt-1-ep00000.csv").string());
  ASSERT_TRUE(traj);
  EXPECT_EQ(traj->columns, (std::vector<std::string>{"t", "x"}));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir / "trajectories"), {}), 1);  // b had none
  EXPECT_NE(mixSeed(1), mixSeed(2));
  EXPECT_EQ(mixSeed(7), mixSeed(7));
}

}  // namespace
}  // namespace tangent::eval
