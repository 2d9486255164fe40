#include "plot.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>

namespace tangent::eval {
namespace {

int countColour(const cv::Mat& img, cv::Vec3b bgr) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) n += img.at<cv::Vec3b>(y, x) == bgr;
  return n;
}

TEST(Plot, DrawsLinesAndBarsSideBySide) {
  Chart lines;
  lines.title = "success";
  lines.y_label = "%";
  lines.categories = {"ckpt-1", "ckpt-2", "ckpt-3"};
  lines.series = {{"with", {10, 20, 30}}, {"without", {5, std::nan(""), 25}}};
  Chart bars = lines;
  bars.bars = true;
  const auto path = (std::filesystem::temp_directory_path() / "tangent_plot_test.png").string();
  ASSERT_TRUE(writeCharts({lines, bars}, path).empty());
  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 2 * 560);
  EXPECT_EQ(img.rows, 400);
  // the first series' colour fills the bars of the right half, and marks the left one's points
  const cv::Vec3b first(180, 119, 31);
  EXPECT_GT(countColour(img(cv::Rect(560, 0, 560, 400)), first), 2000);
  EXPECT_GT(countColour(img(cv::Rect(0, 0, 560, 400)), first), 50);
}

TEST(Plot, ReportsAnUnwritablePath) {
  Chart c;
  c.categories = {"a"};
  c.series = {{"s", {1}}};
  const auto errors = writeCharts({c}, "/no/such/folder/plot.png");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors.front().file, "/no/such/folder/plot.png");
}

}  // namespace
}  // namespace tangent::eval
