#include "tangent/calib/board.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/aruco/charuco.hpp>

#include "calib_fixture.hpp"

namespace tangent::calib {
namespace {

using ::testing::HasSubstr;

BoardSpec ok(const Result<BoardSpec>& r) {
  if (!r) ADD_FAILURE() << r.message();
  return r ? *r : BoardSpec{};
}

// the first problem found (the reader reports in document order)
Diagnostic bad(const Result<BoardSpec>& r) {
  if (r) ADD_FAILURE() << "accepted";
  return r ? Diagnostic{} : r.error();
}

TEST(Board, SpecRoundTrips) {
  for (const BoardSpec& b : {testing::charuco(), testing::chessboard()}) {
    const BoardSpec back = ok(parseBoardSpec(writeBoardSpec(b, "print at 84.67 dpi\nsecond line"), "b.yaml"));
    EXPECT_EQ(back.type, b.type);
    EXPECT_EQ(back.squares_x, b.squares_x);
    EXPECT_EQ(back.squares_y, b.squares_y);
    EXPECT_EQ(back.square_size_m, b.square_size_m);
    EXPECT_EQ(back.marker_size_m, b.marker_size_m);
    if (b.type == BoardType::kCharuco) {
      EXPECT_EQ(back.dictionary, b.dictionary);
    }
  }
}

TEST(Board, TheBundledSampleReads) {
  const BoardSpec b = ok(readBoardSpec(std::string(TANGENT_SOURCE_DIR) + "/data/calib/charuco_9x7_30mm.yaml"));
  EXPECT_EQ(b.type, BoardType::kCharuco);
  EXPECT_EQ(b.cornerCount(), 48);
}

TEST(Board, BadSpecsNameLineAndKey) {
  const std::string head = "format: tangent/board\nversion: 1\n";
  struct Case {
    std::string text, where;
  } cases[] = {
      {head + "type: charuco\nsquares: [9, 7]\nsquare_size: 0.03\nmarker_size: 0.04\ndictionary: DICT_5X5_100\n",
       "b.yaml:6:14: marker_size: marker_size must be finite, > 0 and smaller than square_size"},
      {head + "type: charuco\nsquares: [9, 7]\nsquare_size: nan\nmarker_size: 0.02\ndictionary: DICT_5X5_100\n",
       "b.yaml:5:14: square_size: must be a finite number"},
      {head + "type: charuco\nsquares: [9, 7]\nsquare_size: 0.03\nmarker_size: 0.02\ndictionary: DICT_9X9\n",
       "b.yaml:7:13: dictionary: unknown dictionary 'DICT_9X9'"},
      {head + "type: charuco\nsquares: [30, 30]\nsquare_size: 0.03\nmarker_size: 0.02\ndictionary: DICT_4X4_50\n",
       "dictionary: the board needs 450 markers but DICT_4X4_50 has only 50"},
      {head + "type: hexagons\n", "b.yaml:3:7: type: unknown board type 'hexagons'"},
      {head + "type: chessboard\nsquares: [2, 7]\nsquare_size: 0.03\n", "b.yaml:4:10: squares: squares must be between 3"},
      {head + "type: chessboard\nsquares: 9\nsquare_size: 0.03\n", "b.yaml:4:10: squares: expected [squares_x, squares_y]"},
      {head + "type: chessboard\nsquares: [9, 6]\n", "square_size: missing required key"},
      {"format: tangent/camera\nversion: 1\n", "b.yaml:1:9: format: unknown format 'tangent/camera' (expected 'tangent/board')"},
      {head + "type: [", "b.yaml:3:1: YAML syntax error"},
  };
  for (const auto& c : cases) EXPECT_THAT(bad(parseBoardSpec(c.text, "b.yaml")).str(), HasSubstr(c.where)) << c.text;
  EXPECT_THAT(bad(readBoardSpec("/no/board.yaml")).str(), HasSubstr("/no/board.yaml:0:0: cannot open file"));
}

TEST(Board, EveryProblemIsReportedInOnePass) {
  const auto r = parseBoardSpec("format: tangent/board\nversion: 1\ntype: hexagons\nsquares: 9\n", "b.yaml");
  ASSERT_FALSE(r);
  ASSERT_EQ(r.errors().size(), 3u) << r.message();
  EXPECT_EQ(r.errors()[0].str(), "b.yaml:3:7: type: unknown board type 'hexagons' (expected charuco or chessboard)");
  EXPECT_EQ(r.errors()[1].str(), "b.yaml:4:10: squares: expected [squares_x, squares_y]");
  EXPECT_EQ(r.errors()[2].str(), "b.yaml:1:1: square_size: missing required key");
}

TEST(Board, CornerIdsFollowOpenCvCharuco) {
  const BoardSpec b = testing::charuco();
  const auto cv_board = cv::aruco::CharucoBoard::create(b.squares_x, b.squares_y, 0.03f, 0.022f,
                                                        cv::aruco::getPredefinedDictionary(cv::aruco::DICT_5X5_100));
  ASSERT_EQ(static_cast<int>(cv_board->chessboardCorners.size()), b.cornerCount());
  for (int id = 0; id < b.cornerCount(); ++id) {
    const auto& p = cv_board->chessboardCorners[static_cast<std::size_t>(id)];
    EXPECT_NEAR(b.corner_board(id).x(), p.x, 1e-6);
    EXPECT_NEAR(b.corner_board(id).y(), p.y, 1e-6);
  }
}

// our texture must be the board OpenCV detects: compare with OpenCV's own drawing
TEST(Board, PictureMatchesOpenCvsCharucoDrawing) {
  const BoardSpec b = testing::charuco();
  const int pps = 70;
  const Image8 ours = renderBoard(b, pps);
  EXPECT_EQ(ours.width, (b.squares_x + 2) * pps);
  EXPECT_EQ(ours.height, (b.squares_y + 2) * pps);
  const auto cv_board = cv::aruco::CharucoBoard::create(b.squares_x, b.squares_y, 0.03f, 0.022f,
                                                        cv::aruco::getPredefinedDictionary(cv::aruco::DICT_5X5_100));
  cv::Mat theirs;
  cv_board->draw(cv::Size(b.squares_x * pps, b.squares_y * pps), theirs, 0, 1);
  int differ = 0, total = 0;
  for (int y = 0; y < theirs.rows; ++y)
    for (int x = 0; x < theirs.cols; ++x) {
      ++total;
      if (std::abs(int(ours.at(x + pps, y + pps)) - int(theirs.at<std::uint8_t>(y, x))) > 128) ++differ;
    }
  // only edge pixels may differ: OpenCV snaps marker cells to whole pixels, we anti-alias
  EXPECT_LT(differ, total * 3 / 100);
  // and every square and every marker cell agrees at its centre
  const double cell = 0.022 / 7;
  for (int sy = 0; sy < b.squares_y; ++sy)
    for (int sx = 0; sx < b.squares_x; ++sx)
      for (int r = 0; r < 7; ++r)
        for (int c = 0; c < 7; ++c) {
          const double x = sx * 0.03 + 0.004 + (c + 0.5) * cell, y = sy * 0.03 + 0.004 + (r + 0.5) * cell;
          const int px = static_cast<int>(x / 0.03 * pps), py = static_cast<int>(y / 0.03 * pps);
          EXPECT_EQ(ours.at(px + pps, py + pps) > 127, theirs.at<std::uint8_t>(py, px) > 127) << sx << "," << sy;
        }
  // the border is white
  EXPECT_EQ(ours.at(3, 3), 255);
}

TEST(Board, TextureSeparatesCellsAtEveryEdge) {
  const BoardTexture tex(testing::charuco());
  long a = 0, b = 0;
  EXPECT_EQ(tex.albedo(0.015, 0.015, &a), 0.0f);  // square (0, 0) is black
  EXPECT_EQ(tex.albedo(0.045, 0.002, &b), 1.0f);  // white margin of square (1, 0)
  EXPECT_NE(a, b);
  EXPECT_LT(tex.albedo(-0.05, 0.0), 0.0f);  // beyond the one-square border
  EXPECT_EQ(tex.albedo(-0.01, 0.0), 1.0f);  // inside the border
}

TEST(Board, ChessboardAmbiguityFollowsCornerParity) {
  EXPECT_TRUE(testing::chessboard().poseUnambiguous());  // 8 x 5
  BoardSpec even = testing::chessboard();
  even.squares_y = 7;  // 8 x 6
  EXPECT_FALSE(even.poseUnambiguous());
  EXPECT_TRUE(testing::charuco().poseUnambiguous());
}

}  // namespace
}  // namespace tangent::calib
