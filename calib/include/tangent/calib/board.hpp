#pragma once
// Calibration targets: a chessboard or a ChArUco board (OpenCV's layout), their spec file
// (format: tangent/board) and their printable picture.
//
// Board frame (OpenCV's ChArUco convention, used for both types): origin at the outer top-left
// corner of the square grid, x along the squares_x columns, y down along the squares_y rows,
// z = x cross y, pointing into the board (away from a camera that sees the printed side).
// Square (sx, sy) is black when sx + sy is even. Inner corner (i, j) sits at
// ((i + 1) s, (j + 1) s, 0) and has id j * (squares_x - 1) + i, as OpenCV's ChArUco corner ids.
// The printed sheet adds a white border one square wide on every side (a chessboard detector
// needs the quiet zone).

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

#include "tangent/calib/image.hpp"
#include "tangent/core/diagnostic.hpp"

namespace tangent::calib {

enum class BoardType { kChessboard, kCharuco };

struct BoardSpec {
  BoardType type = BoardType::kCharuco;
  int squares_x = 0;  // squares along x (columns)
  int squares_y = 0;  // squares along y (rows)
  double square_size_m = 0;
  double marker_size_m = 0;  // ChArUco only: side of the ArUco marker inside each white square
  std::string dictionary = "DICT_5X5_100";  // ChArUco only: an OpenCV predefined dictionary

  // Empty when usable, else what is wrong (sizes, marker fits its square, dictionary known and
  // large enough for the board's markers).
  std::string check() const;

  int cornersX() const { return squares_x - 1; }
  int cornersY() const { return squares_y - 1; }
  int cornerCount() const { return cornersX() * cornersY(); }
  // inner corner in the board frame (metres)
  Eigen::Vector3d corner_board(int id) const;
  double borderM() const { return square_size_m; }
  // Under a 180 degree turn a chessboard maps onto itself unless its inner corner counts have
  // different parity; then its pose is ambiguous (ChArUco boards never are).
  bool poseUnambiguous() const;
};

const char* toString(BoardType type);

// `tangent/board` YAML; every problem names file:line:column:key
Result<BoardSpec> parseBoardSpec(const std::string& text, const std::string& filename);
Result<BoardSpec> readBoardSpec(const std::string& path);
// `print_note` is appended as YAML comments (how to print the picture at true scale)
std::string writeBoardSpec(const BoardSpec& spec, const std::string& print_note = "");

// The printed pattern as a function on the board plane. Shared by the printable picture and
// the synthetic camera, so a synthetic image shows exactly the board the detector expects.
class BoardTexture {
 public:
  explicit BoardTexture(const BoardSpec& spec);  // spec.check() must be empty
  ~BoardTexture();
  BoardTexture(BoardTexture&&) noexcept;
  BoardTexture& operator=(BoardTexture&&) noexcept;

  // Albedo at a board-plane point (metres): 0 black, 1 white, negative outside the sheet.
  // `cell` (may be null) receives an id that differs on the two sides of every edge, so a
  // renderer knows when a pixel is uniform.
  float albedo(double x_m, double y_m, long* cell = nullptr) const;
  const BoardSpec& spec() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Printable picture: the sheet at `pixels_per_square` (4x4 supersampled, so edges of markers
// that do not fall on pixel boundaries are anti-aliased).
Image8 renderBoard(const BoardSpec& spec, int pixels_per_square);

}  // namespace tangent::calib
