#pragma once
// Finding a calibration board in one grey image: the inner corners by id (sub-pixel) and how
// sharp the image is, or the reason it cannot be used.

#include <Eigen/Core>

#include <string>
#include <vector>

#include "tangent/calib/board.hpp"
#include "tangent/calib/image.hpp"

namespace tangent::calib {

struct DetectOptions {
  // Images whose board edges are wider than this are refused as too blurred. The edge width is
  // contrast / steepest gradient over the board area: about 2 px for a sharp image and
  // 2.5 sigma for a Gaussian defocus of sigma px.
  double max_edge_width_px = 4.0;
  // fewer corners than this and the view is refused (a pose needs well spread points)
  int min_corners = 8;
};

struct BoardDetection {
  std::string image;  // where it came from, for reports
  int width = 0, height = 0;
  bool ok = false;
  std::string reason;  // why it was refused (empty when ok)
  std::vector<int> ids;                    // corner ids (BoardSpec::corner_board)
  std::vector<Eigen::Vector2d> corners_px;  // same order as ids
  double edge_width_px = 0;                // 0 when the board was not found
};

BoardDetection detectBoard(const BoardSpec& board, const Image8& gray, const DetectOptions& options,
                           const std::string& name = "");

}  // namespace tangent::calib
