#include "tangent/calib/detection.hpp"

#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "detail/aruco_util.hpp"

namespace tangent::calib {

namespace {

cv::Mat wrap(const Image8& gray) {
  return cv::Mat(gray.height, gray.width, CV_8UC1, const_cast<std::uint8_t*>(gray.pixels.data()));
}

double bilinear(const cv::Mat& m, const cv::Point2f& p) {
  const int x = std::clamp(static_cast<int>(std::floor(p.x)), 0, m.cols - 2);
  const int y = std::clamp(static_cast<int>(std::floor(p.y)), 0, m.rows - 2);
  const double fx = std::clamp(p.x - x, 0.0f, 1.0f), fy = std::clamp(p.y - y, 0.0f, 1.0f);
  auto v = [&](int xx, int yy) { return static_cast<double>(m.at<std::uint8_t>(yy, xx)); };
  return (1 - fy) * ((1 - fx) * v(x, y) + fx * v(x + 1, y)) + fy * ((1 - fx) * v(x, y + 1) + fx * v(x + 1, y + 1));
}

// findChessboardCorners returns rows of cornersX() points but may start at any of the four
// board corners. Fix the handedness first (the printed side is seen, so board x cross board y
// points into the image like image x cross image y), then the 180 degree turn from the colour
// of square (1, 1), which is black.
void orientChessboard(const BoardSpec& board, const cv::Mat& img, std::vector<cv::Point2f>* c) {
  const int w = board.cornersX(), h = board.cornersY();
  auto at = [&](int i, int j) -> cv::Point2f& { return (*c)[static_cast<std::size_t>(j * w + i)]; };
  const cv::Point2f ex = at(w - 1, 0) - at(0, 0), ey = at(0, h - 1) - at(0, 0);
  if (ex.x * ey.y - ex.y * ey.x < 0)
    for (int j = 0; j < h; ++j) std::reverse(c->begin() + j * w, c->begin() + (j + 1) * w);
  if (!board.poseUnambiguous()) return;
  auto centre = [&](int i, int j) { return (at(i, j) + at(i + 1, j) + at(i, j + 1) + at(i + 1, j + 1)) * 0.25f; };
  const double black = bilinear(img, centre(0, 0));
  const double white = w >= 3 ? bilinear(img, centre(1, 0)) : bilinear(img, centre(0, 1));
  if (black > white) std::reverse(c->begin(), c->end());
}

// contrast / steepest gradient over the board region (see DetectOptions)
double edgeWidth(const cv::Mat& img, const std::vector<cv::Point2f>& corners) {
  std::vector<cv::Point> hull_in, hull;
  for (const auto& p : corners) hull_in.emplace_back(cvRound(p.x), cvRound(p.y));
  cv::convexHull(hull_in, hull);
  cv::Mat mask = cv::Mat::zeros(img.size(), CV_8UC1);
  cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  cv::Mat gx, gy;
  cv::Sobel(img, gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(img, gy, CV_32F, 0, 1, 3, 1.0 / 8);
  std::vector<float> grad, level;
  for (int y = 1; y + 1 < img.rows; ++y)
    for (int x = 1; x + 1 < img.cols; ++x)
      if (mask.at<std::uint8_t>(y, x)) {
        grad.push_back(std::hypot(gx.at<float>(y, x), gy.at<float>(y, x)));
        level.push_back(img.at<std::uint8_t>(y, x));
      }
  if (grad.size() < 100) return 0;
  auto quantile = [](std::vector<float>& v, double q) {
    auto it = v.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), it, v.end());
    return static_cast<double>(*it);
  };
  const double contrast = quantile(level, 0.95) - quantile(level, 0.05);
  const double steepest = quantile(grad, 0.995);
  return steepest > 0 ? contrast / steepest : 1e9;
}

void refineCharucoCorners(const BoardSpec& board, const cv::Mat& img, const std::vector<std::vector<cv::Point2f>>& marker_corners,
                          const std::vector<int>& marker_in_square, double square_px, const std::vector<cv::Point2f>& predicted,
                          std::vector<int>* ids, std::vector<cv::Point2f>* corners);

// ChArUco corners from the detected markers. OpenCV's interpolateCornersCharuco refines with a
// window sized to the distance to the nearest marker corner, which on boards seen at 20-30 px
// per square lets the corner slide onto a marker corner (errors of several pixels). Here: each
// corner is predicted from the homographies of the markers in its two white neighbour squares,
// then refined by refineCharucoCorners.
void charucoCorners(const BoardSpec& board, const cv::Mat& img, const std::vector<std::vector<cv::Point2f>>& marker_corners,
                    const std::vector<int>& marker_ids, std::vector<cv::Point2f>* corners, std::vector<int>* ids) {
  // marker id -> square (OpenCV numbers markers row by row over the white squares)
  std::vector<int> square_of_marker;
  for (int sy = 0; sy < board.squares_y; ++sy)
    for (int sx = 0; sx < board.squares_x; ++sx)
      if ((sx + sy) % 2 == 1) square_of_marker.push_back(sy * board.squares_x + sx);
  std::vector<int> marker_in_square(static_cast<std::size_t>(board.squares_x * board.squares_y), -1);
  for (std::size_t k = 0; k < marker_ids.size(); ++k) {
    const int id = marker_ids[k];
    if (id >= 0 && id < static_cast<int>(square_of_marker.size()))
      marker_in_square[static_cast<std::size_t>(square_of_marker[static_cast<std::size_t>(id)])] = static_cast<int>(k);
  }
  const double s = board.square_size_m, off = (s - board.marker_size_m) / 2, m = board.marker_size_m;
  std::vector<cv::Mat> homography(marker_ids.size());
  std::vector<double> spacing_px;
  std::vector<cv::Point2f> predicted;
  for (int j = 0; j < board.cornersY(); ++j)
    for (int i = 0; i < board.cornersX(); ++i) {
      const cv::Point2f target(static_cast<float>((i + 1) * s), static_cast<float>((j + 1) * s));
      cv::Point2f sum(0, 0);
      int n = 0;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const int sx = i + dx, sy = j + dy;
          const int k = marker_in_square[static_cast<std::size_t>(sy * board.squares_x + sx)];
          if (k < 0) continue;
          cv::Mat& H = homography[static_cast<std::size_t>(k)];
          if (H.empty()) {
            const float x0 = static_cast<float>(sx * s + off), y0 = static_cast<float>(sy * s + off), mm = static_cast<float>(m);
            const std::vector<cv::Point2f> src{{x0, y0}, {x0 + mm, y0}, {x0 + mm, y0 + mm}, {x0, y0 + mm}};
            H = cv::getPerspectiveTransform(src, marker_corners[static_cast<std::size_t>(k)]);
          }
          std::vector<cv::Point2f> in{target}, out;
          cv::perspectiveTransform(in, out, H);
          sum += out[0];
          ++n;
          // pixels per metre near this corner, from the marker's own size
          std::vector<cv::Point2f> unit{target, target + cv::Point2f(static_cast<float>(s), 0)}, unit_px;
          cv::perspectiveTransform(unit, unit_px, H);
          spacing_px.push_back(cv::norm(unit_px[1] - unit_px[0]));
        }
      // a corner between two markers is located by both; one alone is at the board's edge
      if (n == 0) continue;
      const cv::Point2f p = sum * (1.0f / static_cast<float>(n));
      if (p.x < 1 || p.y < 1 || p.x > img.cols - 2 || p.y > img.rows - 2) continue;
      predicted.push_back(p);
      ids->push_back(j * board.cornersX() + i);
    }
  if (predicted.empty()) return;
  std::nth_element(spacing_px.begin(), spacing_px.begin() + static_cast<std::ptrdiff_t>(spacing_px.size() / 2), spacing_px.end());
  const double square_px = spacing_px[spacing_px.size() / 2];
  // first pass: a window inside the corner-to-marker gap, for a local homography good enough to
  // place the mask of the second pass
  std::vector<cv::Point2f> first = predicted;
  const int win = std::clamp(static_cast<int>(0.75 * square_px * off / s), 2, 11);
  cv::cornerSubPix(img, first, cv::Size(win, win), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
  refineCharucoCorners(board, img, marker_corners, marker_in_square, square_px, first, ids, corners);
}

// Foerstner's corner operator (the equation cv::cornerSubPix solves: the corner is the point
// every image gradient is orthogonal to) over a window of 0.4 squares, using only the pixels on
// a cross along the corner's two edges, as wide as the gap to the markers. cornerSubPix cannot
// leave the markers out, so it must keep its whole window inside that gap, a few pixels at
// 20-30 px per square, where sensor noise then dominates (0.15 px errors against 0.04 here).
void refineCharucoCorners(const BoardSpec& board, const cv::Mat& img, const std::vector<std::vector<cv::Point2f>>& marker_corners,
                          const std::vector<int>& marker_in_square, double square_px, const std::vector<cv::Point2f>& predicted,
                          std::vector<int>* ids, std::vector<cv::Point2f>* corners) {
  cv::Mat gx, gy;
  cv::Sobel(img, gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(img, gy, CV_32F, 0, 1, 3, 1.0 / 8);
  const double s = board.square_size_m, off = (s - board.marker_size_m) / 2, m = board.marker_size_m;
  const int R = std::clamp(static_cast<int>(0.4 * square_px), 2, 25);
  const double sigma = 0.6 * R;
  // blur and the Sobel support spread a marker's edges: keep 1.5 px (in board units) away
  const double pad = 1.5 * s / square_px;
  std::vector<cv::Point2f> kept;
  std::vector<int> kept_ids;
  for (std::size_t c = 0; c < predicted.size(); ++c) {
    const int id = (*ids)[c], i = id % board.cornersX(), j = id / board.cornersX();
    // image -> board, to place the cross: the homography of the neighbouring first-pass corners,
    // else (fewer than four of them) that of a neighbouring marker
    cv::Mat H_board_image;
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        const int sx = i + dx, sy = j + dy;
        const int k = marker_in_square[static_cast<std::size_t>(sy * board.squares_x + sx)];
        if (k < 0 || !H_board_image.empty()) continue;
        const float x0 = static_cast<float>(sx * s + off), y0 = static_cast<float>(sy * s + off), mm = static_cast<float>(m);
        const std::vector<cv::Point2f> dst{{x0, y0}, {x0 + mm, y0}, {x0 + mm, y0 + mm}, {x0, y0 + mm}};
        H_board_image = cv::getPerspectiveTransform(marker_corners[static_cast<std::size_t>(k)], dst);
      }
    {
      std::vector<cv::Point2f> board_pts, image_pts;
      for (std::size_t o = 0; o < predicted.size(); ++o) {
        const int oi = (*ids)[o] % board.cornersX(), oj = (*ids)[o] / board.cornersX();
        if (std::abs(oi - i) > 1 || std::abs(oj - j) > 1) continue;
        board_pts.emplace_back(static_cast<float>((oi + 1) * s), static_cast<float>((oj + 1) * s));
        image_pts.push_back(predicted[o]);
      }
      if (board_pts.size() >= 4) {
        const cv::Mat H_local = cv::findHomography(image_pts, board_pts, 0);
        if (!H_local.empty()) H_board_image = H_local;
      }
    }
    const cv::Matx33d H(H_board_image);
    const double cx_m = (i + 1) * s, cy_m = (j + 1) * s;
    // Keep a cross along the corner's two edge lines, as wide as the gap to the markers. The
    // region must be symmetric about both lines: a pixel whose mirror image across an edge is
    // left out biases the corner toward its own side (a cut only on the white side of an edge,
    // where the markers are, moved corners by 0.2 px).
    auto usable = [&](int x, int y) {
      const cv::Vec3d b = H * cv::Vec3d(x, y, 1.0);
      const double du = std::abs(b[0] / b[2] - cx_m), dv = std::abs(b[1] / b[2] - cy_m);
      return std::max(du, dv) < s - pad && std::min(du, dv) < off - pad;
    };
    cv::Point2d q = predicted[c];
    bool converged = false;
    for (int it = 0; it < 30; ++it) {
      const int px = cvRound(q.x), py = cvRound(q.y);
      double a = 0, b = 0, d = 0, bx = 0, by = 0;
      for (int y = std::max(1, py - R); y <= std::min(img.rows - 2, py + R); ++y)
        for (int x = std::max(1, px - R); x <= std::min(img.cols - 2, px + R); ++x) {
          if (!usable(x, y)) continue;
          const double w = std::exp(-((x - q.x) * (x - q.x) + (y - q.y) * (y - q.y)) / (2 * sigma * sigma));
          const double u = gx.at<float>(y, x), v = gy.at<float>(y, x);
          const double guu = w * u * u, guv = w * u * v, gvv = w * v * v;
          a += guu;
          b += guv;
          d += gvv;
          bx += guu * x + guv * y;
          by += guv * x + gvv * y;
        }
      const double det = a * d - b * b;
      // two edge directions are needed to pin a point; a flat or single-edge window cannot
      if (!(det > 1e-6 * (a + d) * (a + d))) break;
      const cv::Point2d next((d * bx - b * by) / det, (a * by - b * bx) / det);
      const double step = cv::norm(next - q);
      q = next;
      if (step < 1e-4) {
        converged = true;
        break;
      }
    }
    // a corner that wandered off its prediction locked onto something else: drop it
    if (!converged || cv::norm(q - cv::Point2d(predicted[c])) > 0.25 * square_px) continue;
    kept.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
    kept_ids.push_back(id);
  }
  // Leave-one-out check against the neighbours: a corner that slid onto a marker corner or a
  // noise blob disagrees with the homography (or, at the board's corners, the affine map) of
  // its refined neighbours by far more than lens curvature over two squares can explain.
  corners->clear();
  ids->clear();
  for (std::size_t c = 0; c < kept.size(); ++c) {
    const int i = kept_ids[c] % board.cornersX(), j = kept_ids[c] / board.cornersX();
    std::vector<cv::Point2f> board_pts, image_pts;
    for (std::size_t o = 0; o < kept.size(); ++o) {
      const int oi = kept_ids[o] % board.cornersX(), oj = kept_ids[o] / board.cornersX();
      if (o == c || std::abs(oi - i) > 1 || std::abs(oj - j) > 1) continue;
      board_pts.emplace_back(static_cast<float>(oi * s), static_cast<float>(oj * s));
      image_pts.push_back(kept[o]);
    }
    std::vector<cv::Point2f> in{cv::Point2f(static_cast<float>(i * s), static_cast<float>(j * s))}, out;
    double limit = 0;
    if (board_pts.size() >= 4) {
      const cv::Mat Hn = cv::findHomography(board_pts, image_pts, 0);
      if (Hn.empty()) continue;
      cv::perspectiveTransform(in, out, Hn);
      // a homography cannot follow lens curvature, whose share grows with the square size in
      // pixels (a fisheye board seen close bends by a pixel or more over two squares); a corner
      // that slid onto a marker corner is off by the gap to the marker, 13% of a square here
      limit = std::max(0.5, 0.05 * square_px);
    } else if (board_pts.size() == 3) {
      const cv::Mat A = cv::getAffineTransform(board_pts, image_pts);
      cv::transform(in, out, A);
      limit = 1.0 + 0.05 * square_px;  // an affine map ignores perspective and curvature
    } else {
      continue;  // an isolated corner cannot be checked: leave it out
    }
    if (cv::norm(out[0] - kept[c]) > limit) continue;
    corners->push_back(kept[c]);
    ids->push_back(kept_ids[c]);
  }
}

std::string fmt1(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

}  // namespace

BoardDetection detectBoard(const BoardSpec& board, const Image8& gray, const DetectOptions& options,
                           const std::string& name) {
  BoardDetection d;
  d.image = name;
  d.width = gray.width;
  d.height = gray.height;
  if (gray.empty() || gray.channels != 1) {
    d.reason = "not a grey image";
    return d;
  }
  const cv::Mat img = wrap(gray);
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  if (board.type == BoardType::kChessboard) {
    const cv::Size pattern(board.cornersX(), board.cornersY());
    // FAST_CHECK: a cheap pre-test for a chessboard-like pattern before the quad search, which
    // otherwise spends seconds on strongly curved (fisheye) boards; same corners when found
    if (!cv::findChessboardCorners(img, pattern, corners,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK)) {
      d.reason = "board not found";
      return d;
    }
    // the refinement window must stay inside the corner's own four squares
    double spacing = 1e9;
    for (int j = 0; j < board.cornersY(); ++j)
      for (int i = 0; i + 1 < board.cornersX(); ++i) {
        const auto& a = corners[static_cast<std::size_t>(j * board.cornersX() + i)];
        spacing = std::min(spacing, static_cast<double>(cv::norm(a - corners[static_cast<std::size_t>(j * board.cornersX() + i + 1)])));
      }
    const int win = std::clamp(static_cast<int>(spacing / 3), 2, 11);
    cv::cornerSubPix(img, corners, cv::Size(win, win), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
    orientChessboard(board, img, &corners);
    for (int i = 0; i < board.cornerCount(); ++i) ids.push_back(i);
  } else {
    const auto dict = detail::dictionary(board.dictionary);
    auto params = cv::aruco::DetectorParameters::create();
    // no marker-corner refinement: its window reaches the chessboard corners a few pixels away
    // and drags the marker corners onto them; the contour corners are good enough to predict
    // the chessboard corners, which are refined instead
    params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_NONE;
    std::vector<std::vector<cv::Point2f>> marker_corners, rejected;
    std::vector<int> marker_ids;
    cv::aruco::detectMarkers(img, dict, marker_corners, marker_ids, params, rejected);
    if (marker_ids.empty()) {
      d.reason = "board not found (no ArUco markers of " + board.dictionary + ")";
      return d;
    }
    charucoCorners(board, img, marker_corners, marker_ids, &corners, &ids);
    if (ids.empty()) {
      d.reason = "board not found (markers seen, but no corner between two of them)";
      return d;
    }
  }
  if (static_cast<int>(ids.size()) < options.min_corners) {
    d.reason = "only " + std::to_string(ids.size()) + " board corners found (need " + std::to_string(options.min_corners) + ")";
    return d;
  }
  d.edge_width_px = edgeWidth(img, corners);
  if (d.edge_width_px > options.max_edge_width_px) {
    d.reason = "too blurred (edge width " + fmt1(d.edge_width_px) + " px > " + fmt1(options.max_edge_width_px) + ")";
    return d;
  }
  for (std::size_t k = 0; k < ids.size(); ++k) {
    d.ids.push_back(ids[k]);
    d.corners_px.emplace_back(corners[k].x, corners[k].y);
  }
  d.ok = true;
  return d;
}

}  // namespace tangent::calib
