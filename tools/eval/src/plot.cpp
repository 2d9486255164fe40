#include "plot.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tangent::eval {
namespace {

const cv::Scalar kPalette[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214}, {189, 103, 148}};
constexpr int kWidth = 560, kHeight = 400;

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, int align = 0, bool bold = false) {
  int base = 0;
  const cv::Size size = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, bold ? 2 : 1, &base);
  at.x -= align == 1 ? size.width / 2 : align == 2 ? size.width : 0;
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, {30, 30, 30}, bold ? 2 : 1, cv::LINE_AA);
}

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, std::abs(v) >= 100 || v == std::floor(v) ? "%.0f" : std::abs(v) >= 1 ? "%.1f" : "%.2g", v);
  return b;
}

void draw(cv::Mat& img, const Chart& c) {
  const int left = 70, right = 20, top = 40, bottom = 80;
  const cv::Rect plot(left, top, kWidth - left - right, kHeight - top - bottom);
  double lo = c.y_min, hi = c.y_max;
  if (hi <= lo) {
    lo = 0;
    hi = 0;
    for (const auto& s : c.series)
      for (double v : s.values)
        if (std::isfinite(v)) hi = std::max(hi, v), lo = std::min(lo, v);
    if (hi <= lo) hi = lo + 1;
    hi += 0.08 * (hi - lo);
  }
  text(img, c.title, {kWidth / 2, 24}, 0.55, 1, true);
  cv::rectangle(img, plot, {120, 120, 120}, 1);
  auto y_of = [&](double v) { return plot.y + plot.height - static_cast<int>(std::lround((v - lo) / (hi - lo) * plot.height)); };
  for (int i = 0; i <= 5; ++i) {
    const double v = lo + (hi - lo) * i / 5;
    const int y = y_of(v);
    cv::line(img, {plot.x, y}, {plot.x + plot.width, y}, {225, 225, 225}, 1);
    text(img, number(v), {plot.x - 6, y + 5}, 0.4, 2);
  }
  cv::Mat rotated;
  {
    cv::Mat label(24, plot.height, CV_8UC3, cv::Scalar(255, 255, 255));
    text(label, c.y_label, {plot.height / 2, 17}, 0.45, 1);
    cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    rotated.copyTo(img(cv::Rect(4, plot.y, rotated.cols, rotated.rows)));
  }
  const int n = static_cast<int>(c.categories.size());
  const double slot = static_cast<double>(plot.width) / std::max(1, n);
  for (int i = 0; i < n; ++i)
    text(img, c.categories[static_cast<std::size_t>(i)], {plot.x + static_cast<int>((i + 0.5) * slot), plot.y + plot.height + 18}, 0.4, 1);
  const int m = static_cast<int>(c.series.size());
  for (int s = 0; s < m; ++s) {
    const cv::Scalar color = kPalette[s % 5];
    const auto& values = c.series[static_cast<std::size_t>(s)].values;
    cv::Point last(-1, -1);
    for (int i = 0; i < n && i < static_cast<int>(values.size()); ++i) {
      const double v = values[static_cast<std::size_t>(i)];
      if (!std::isfinite(v)) {
        last = {-1, -1};
        continue;
      }
      if (c.bars) {
        const double w = slot * 0.8 / m;
        const int x0 = plot.x + static_cast<int>(i * slot + slot * 0.1 + s * w);
        cv::rectangle(img, cv::Point(x0, y_of(v)), cv::Point(x0 + static_cast<int>(w) - 2, y_of(lo)), color, cv::FILLED);
        text(img, number(v), {x0 + static_cast<int>(w / 2), y_of(v) - 4}, 0.35, 1);
      } else {
        const cv::Point p(plot.x + static_cast<int>((i + 0.5) * slot), y_of(v));
        if (last.x >= 0) cv::line(img, last, p, color, 2, cv::LINE_AA);
        cv::circle(img, p, 4, color, cv::FILLED, cv::LINE_AA);
        last = p;
      }
    }
    // legend under the axis labels
    const int lx = plot.x + s * (plot.width / std::max(1, m)), ly = kHeight - 22;
    cv::rectangle(img, cv::Rect(lx, ly - 10, 14, 10), color, cv::FILLED);
    text(img, c.series[static_cast<std::size_t>(s)].name, {lx + 20, ly}, 0.42);
  }
}

}  // namespace

Diagnostics writeCharts(const std::vector<Chart>& charts, const std::string& path) {
  cv::Mat img(kHeight, kWidth * static_cast<int>(std::max<std::size_t>(1, charts.size())), CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < charts.size(); ++i) {
    cv::Mat part = img(cv::Rect(static_cast<int>(i) * kWidth, 0, kWidth, kHeight));
    draw(part, charts[i]);
  }
  try {
    if (!cv::imwrite(path, img)) return {{path, 0, 0, "", "cannot write the PNG"}};
  } catch (const cv::Exception& e) {
    return {{path, 0, 0, "", std::string("cannot write the PNG: ") + e.what()}};
  }
  return {};
}

}  // namespace tangent::eval
