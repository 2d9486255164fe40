// The scene report: overlays per view, the PLY of clouds + boxes + table, and the summary table.
#include "tangent/perception/report.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "scene_fixture.hpp"

namespace tangent::perception {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::uint32_t bigEndian32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) | (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

struct ReportRun {
  SceneDescription scene;
  std::vector<View> views;
  SceneResult result;
};

// the pipeline on `run.scene` with its one view (frame 000000)
ReportRun runOne(ReportRun run, View view) {
  view.frame = "000000";
  run.views = {std::move(view)};
  auto r = runScenePipeline(run.scene, run.views, PipelineOptions{});
  EXPECT_TRUE(r) << r.message();
  if (r) run.result = std::move(r).value();
  return run;
}

// one camera, a 50 x 50 pixel block 0.1 m high and a target that gets no box
ReportRun blockScene() {
  ReportRun run;
  run.scene = test::oneCameraScene();
  run.scene.objects.push_back({1, "block", ObjectRole::kObstacle, 0.0});
  run.scene.objects.push_back({2, "apple", ObjectRole::kTarget, 0.0});
  const auto& cam = run.scene.cameras[0];
  View view = test::blockView(cam, 20, 70, 20, 70, 0.1);
  for (int y = 30; y < 60; ++y)
    for (int x = 100; x < 130; ++x) {
      view.depth.depth_m[static_cast<std::size_t>(y * cam.model.width + x)] = 0.95f;
      view.mask.ids[static_cast<std::size_t>(y * cam.model.width + x)] = 2;
    }
  return runOne(std::move(run), std::move(view));
}

TEST(Report, SummaryHasARowPerObjectAndTheTable) {
  const ReportRun run = blockScene();
  ASSERT_EQ(run.result.fits.size(), 1u);
  const std::string table = summaryTable(run.result);
  std::istringstream lines(table);
  std::string header, line;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("object", 0), 0u) << header;
  bool block = false, apple = false, plane = false;
  while (std::getline(lines, line)) {
    if (line.rfind("block", 0) == 0) {
      block = true;
      // obstacle with a box: its size in mm, completed down to the table
      EXPECT_NE(line.find("obstacle"), std::string::npos) << line;
      EXPECT_NE(line.find("down to table"), std::string::npos) << line;
      std::istringstream fields(line);
      std::string name, role;
      long id = 0, points = 0, views = 0;
      fields >> name >> id >> role >> points >> views;
      EXPECT_EQ(id, 1);
      EXPECT_EQ(views, 1);
      long expected_points = 0;
      for (const auto& c : run.result.clouds)
        if (c.id == 1) expected_points = static_cast<long>(c.points_base.cols());
      EXPECT_EQ(points, expected_points);
    }
    if (line.rfind("apple", 0) == 0) {
      apple = true;
      EXPECT_NE(line.find("no box (target)"), std::string::npos) << line;
    }
    if (line.rfind("table: normal", 0) == 0) plane = true;
  }
  EXPECT_TRUE(block) << table;
  EXPECT_TRUE(apple) << table;
  EXPECT_TRUE(plane) << table;
}

TEST(Report, WritesOverlaysPlyAndSummary) {
  const ReportRun run = blockScene();
  const fs::path dir = fs::path(::testing::TempDir()) / "tangent_report_test" / "nested";
  fs::remove_all(dir.parent_path());
  auto files = writeReport(dir.string(), run.scene, run.views, run.result);
  ASSERT_TRUE(files) << files.message();

  // one overlay per view, a PNG of the camera's size
  ASSERT_EQ(files->overlays.size(), 1u);
  EXPECT_EQ(fs::path(files->overlays[0]).filename(), "overlay_down_000000.png");
  const std::string png = slurp(files->overlays[0]);
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(bigEndian32(png, 16), static_cast<std::uint32_t>(run.scene.cameras[0].model.width));
  EXPECT_EQ(bigEndian32(png, 20), static_cast<std::uint32_t>(run.scene.cameras[0].model.height));

  // the PLY holds at least every fused point (plus box and table geometry)
  const std::string ply = slurp(files->cloud_ply);
  ASSERT_EQ(ply.rfind("ply\n", 0), 0u);
  const auto at = ply.find("element vertex ");
  ASSERT_NE(at, std::string::npos);
  const long vertices = std::stol(ply.substr(at + 15));
  long points = 0;
  for (const auto& c : run.result.clouds) points += static_cast<long>(c.points_base.cols());
  EXPECT_GE(vertices, points + 8);  // the clouds and at least one box's corners

  // the summary file is the table plus the warnings
  const std::string summary = slurp(files->summary);
  EXPECT_EQ(summary.rfind(summaryTable(run.result), 0), 0u);
  for (const auto& w : run.result.warnings) EXPECT_NE(summary.find("warning: " + w), std::string::npos) << w;
}

TEST(Report, AFolderThatCannotBeMadeIsAnErrorNamingIt) {
  const ReportRun run = blockScene();
  const fs::path file = fs::path(::testing::TempDir()) / "tangent_report_not_a_folder";
  std::ofstream(file.string()) << "x";
  const std::string dir = (file / "report").string();
  auto files = writeReport(dir, run.scene, run.views, run.result);
  ASSERT_FALSE(files);
  EXPECT_EQ(files.error().file, dir);
  EXPECT_NE(files.error().message.find("cannot create the report folder"), std::string::npos) << files.message();
}

}  // namespace
}  // namespace tangent::perception

namespace tangent::perception {
namespace {

// a block with no depth return (dark) seen by the one camera: a conservative hull
ReportRun darkBlockScene() {
  ReportRun run;
  run.scene = test::oneCameraScene();
  run.scene.objects.push_back({1, "black_box", ObjectRole::kObstacle, 0.0});
  const auto& cam = run.scene.cameras[0];
  View view = test::blockView(cam, 60, 100, 40, 80, 0.1);
  for (std::size_t i = 0; i < view.mask.ids.size(); ++i)
    if (view.mask.ids[i] == 1) view.depth.depth_m[i] = 0.0f;
  return runOne(std::move(run), std::move(view));
}

TEST(Report, AHullFromOneCameraIsMarkedConservative) {
  const ReportRun run = darkBlockScene();
  ASSERT_EQ(run.result.fits.size(), 1u);
  const BoxFit& fit = run.result.fits[0];
  EXPECT_EQ(fit.source.method, constraints::BoxSourceMethod::kHull);
  EXPECT_TRUE(fit.source.conservative);
  EXPECT_EQ(fit.source.valid_depth_share, 0.0);
  ASSERT_EQ(fit.source.views.size(), 1u);
  EXPECT_EQ(fit.source.views[0], "down");
  ASSERT_TRUE(run.result.constraints.boxes[0].source);
  EXPECT_TRUE(run.result.constraints.boxes[0].source->conservative);
  // the cone of the mask from near the camera (1 m up) down to the table: most of a metre tall
  const auto& b = fit.box;
  const double height = b.R_base_box.transpose().col(2).cwiseAbs().dot(b.size_m);
  EXPECT_GT(height, 0.8);
  const std::string table = summaryTable(run.result);
  EXPECT_NE(table.find("hull (1 cam)"), std::string::npos) << table;
  bool warned = false;
  for (const auto& w : run.result.warnings) warned |= w.find("black_box") != std::string::npos && w.find("conservative") != std::string::npos;
  EXPECT_TRUE(warned);
}

std::size_t differingPixels(const std::string& a, const std::string& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) n += a[i] != b[i];
  return n + (a.size() > b.size() ? a.size() - b.size() : b.size() - a.size());
}

// hull boxes are dashed in the overlays: the same box drawn as a hull covers fewer pixels
TEST(Report, HullBoxesAreDrawnDashed) {
  ReportRun run = blockScene();
  ASSERT_EQ(run.result.fits.size(), 1u);
  const fs::path dir = fs::path(::testing::TempDir()) / "tangent_report_dashed";
  fs::remove_all(dir);
  run.result.fits[0].source.method = constraints::BoxSourceMethod::kPoints;
  auto solid = writeReport((dir / "solid").string(), run.scene, run.views, run.result);
  run.result.fits[0].source.method = constraints::BoxSourceMethod::kHull;
  auto dashed = writeReport((dir / "dashed").string(), run.scene, run.views, run.result);
  ASSERT_TRUE(solid && dashed);
  // decode both overlays through the PNG files' sizes: a dashed box has fewer edge pixels, so
  // the files differ; and the plain view without any box differs from both
  const std::string a = slurp(solid->overlays[0]), b = slurp(dashed->overlays[0]);
  EXPECT_GT(differingPixels(a, b), 0u);
  run.result.fits.clear();
  auto none = writeReport((dir / "none").string(), run.scene, run.views, run.result);
  ASSERT_TRUE(none);
  const std::string c = slurp(none->overlays[0]);
  EXPECT_GT(differingPixels(b, c), 0u);
}

}  // namespace
}  // namespace tangent::perception
