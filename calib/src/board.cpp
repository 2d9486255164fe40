#include "tangent/calib/board.hpp"

#include <opencv2/aruco.hpp>

#include <cmath>

#include "detail/aruco_util.hpp"
#include "detail/yaml_util.hpp"
#include "tangent/core/yaml_writer.hpp"

namespace tangent::calib {

const char* toString(BoardType type) { return type == BoardType::kCharuco ? "charuco" : "chessboard"; }

std::string BoardSpec::check() const {
  if (squares_x < 3 || squares_y < 3 || squares_x > 200 || squares_y > 200)
    return "squares must be between 3 and 200 in each direction, got " + std::to_string(squares_x) + "x" +
           std::to_string(squares_y);
  if (!std::isfinite(square_size_m) || !(square_size_m > 0) || square_size_m > 10)
    return "square_size must be a finite length in (0, 10] m";
  if (type == BoardType::kCharuco) {
    if (!std::isfinite(marker_size_m) || !(marker_size_m > 0) || !(marker_size_m < square_size_m))
      return "marker_size must be finite, > 0 and smaller than square_size";
    const int size = detail::dictionarySize(dictionary);
    if (size <= 0) return "unknown dictionary '" + dictionary + "' (e.g. DICT_4X4_50, DICT_5X5_100, DICT_6X6_250)";
    const int markers = squares_x * squares_y / 2;
    if (markers > size)
      return "the board needs " + std::to_string(markers) + " markers but " + dictionary + " has only " +
             std::to_string(size);
  }
  return {};
}

Eigen::Vector3d BoardSpec::corner_board(int id) const {
  const int i = id % cornersX(), j = id / cornersX();
  return {(i + 1) * square_size_m, (j + 1) * square_size_m, 0.0};
}

bool BoardSpec::poseUnambiguous() const {
  return type == BoardType::kCharuco || (cornersX() + cornersY()) % 2 == 1;
}

// ---- spec file

Result<BoardSpec> parseBoardSpec(const std::string& text, const std::string& filename) {
  using detail::YamlNode;
  Diagnostics errors;
  detail::YamlReader r(filename, &errors);
  const auto root = r.parse(text);
  if (!root) return errors;
  r.header(*root, "tangent/board", 1);
  BoardSpec s;
  const YamlNode type = r.required(*root, "type");
  bool type_known = false;
  if (const auto t = r.string(type)) {
    type_known = *t == "charuco" || *t == "chessboard";
    if (type_known)
      s.type = *t == "charuco" ? BoardType::kCharuco : BoardType::kChessboard;
    else
      r.error(type, "unknown board type '" + *t + "' (expected charuco or chessboard)");
  }
  const YamlNode squares = r.required(*root, "squares");
  if (squares.node.IsDefined()) {
    if (!squares.node.IsSequence() || squares.node.size() != 2) {
      r.error(squares, "expected [squares_x, squares_y]");
    } else {
      const auto xy = r.items(squares);
      if (const auto x = detail::positiveInt(r, xy[0])) s.squares_x = *x;
      if (const auto y = detail::positiveInt(r, xy[1])) s.squares_y = *y;
    }
  }
  if (const auto v = r.number(r.required(*root, "square_size"))) s.square_size_m = *v;
  if (type_known && s.type == BoardType::kCharuco) {  // the marker keys only mean something then
    if (const auto v = r.number(r.required(*root, "marker_size"))) s.marker_size_m = *v;
    if (const auto v = r.string(r.required(*root, "dictionary"))) s.dictionary = *v;
  }
  if (!errors.empty()) return errors;
  // the consistency of the values, reported at the key the problem is about
  if (const std::string why = s.check(); !why.empty()) {
    const char* key = why.rfind("square_size", 0) == 0   ? "square_size"
                      : why.rfind("marker_size", 0) == 0 ? "marker_size"
                      : why.rfind("squares", 0) == 0     ? "squares"
                                                         : "dictionary";
    const YamlNode at = r.optional(*root, key);
    r.error(at.node.IsDefined() ? at : YamlNode{root->node, key, root->parent_mark}, why);
    return errors;
  }
  return s;
}

Result<BoardSpec> readBoardSpec(const std::string& path) { return tangent::detail::parseFile(path, parseBoardSpec); }

std::string writeBoardSpec(const BoardSpec& s, const std::string& print_note) {
  std::string out = "format: tangent/board\nversion: 1\ntype: " + std::string(toString(s.type)) + "\n";
  out += "squares: [" + std::to_string(s.squares_x) + ", " + std::to_string(s.squares_y) + "]   # columns (x), rows (y)\n";
  out += "square_size: " + tangent::detail::yamlNumber(s.square_size_m) + "   # m, edge of one chessboard square\n";
  if (s.type == BoardType::kCharuco) {
    out += "marker_size: " + tangent::detail::yamlNumber(s.marker_size_m) + "   # m, edge of one ArUco marker\n";
    out += "dictionary: " + s.dictionary + "\n";
  }
  out += "# inner corners: " + std::to_string(s.cornersX()) + " x " + std::to_string(s.cornersY()) +
         "; board frame: origin at the outer top-left square corner, x right, y down\n";
  if (!print_note.empty()) {
    std::size_t start = 0;
    while (start < print_note.size()) {
      std::size_t end = print_note.find('\n', start);
      if (end == std::string::npos) end = print_note.size();
      out += "# " + print_note.substr(start, end - start) + "\n";
      start = end + 1;
    }
  }
  return out;
}

// ---- texture

struct BoardTexture::Impl {
  BoardSpec spec;
  int bits_side = 0;                        // marker cells per side, border included
  std::vector<int> marker_of_square;        // square index sy * squares_x + sx -> marker id, -1 for black
  std::vector<std::vector<std::uint8_t>> marker_cells;  // per marker id, row-major, 0 or 1
};

BoardTexture::BoardTexture(const BoardSpec& spec) : impl_(std::make_unique<Impl>()) {
  impl_->spec = spec;
  if (spec.type != BoardType::kCharuco) return;
  const cv::Ptr<cv::aruco::Dictionary> dict = detail::dictionary(spec.dictionary);
  impl_->bits_side = dict->markerSize + 2;
  impl_->marker_of_square.assign(static_cast<std::size_t>(spec.squares_x * spec.squares_y), -1);
  // OpenCV numbers the markers row by row over the white squares
  int id = 0;
  for (int sy = 0; sy < spec.squares_y; ++sy)
    for (int sx = 0; sx < spec.squares_x; ++sx) {
      if ((sx + sy) % 2 == 0) continue;
      impl_->marker_of_square[static_cast<std::size_t>(sy * spec.squares_x + sx)] = id;
      cv::Mat m;
      cv::aruco::drawMarker(dict, id, impl_->bits_side, m, 1);
      std::vector<std::uint8_t> cells(static_cast<std::size_t>(impl_->bits_side * impl_->bits_side));
      for (int r = 0; r < impl_->bits_side; ++r)
        for (int c = 0; c < impl_->bits_side; ++c)
          cells[static_cast<std::size_t>(r * impl_->bits_side + c)] = m.at<std::uint8_t>(r, c) > 127 ? 1 : 0;
      impl_->marker_cells.push_back(std::move(cells));
      ++id;
    }
}

BoardTexture::~BoardTexture() = default;
BoardTexture::BoardTexture(BoardTexture&&) noexcept = default;
BoardTexture& BoardTexture::operator=(BoardTexture&&) noexcept = default;
const BoardSpec& BoardTexture::spec() const { return impl_->spec; }

float BoardTexture::albedo(double x, double y, long* cell) const {
  const BoardSpec& s = impl_->spec;
  const double b = s.borderM(), w = s.squares_x * s.square_size_m, h = s.squares_y * s.square_size_m;
  if (!(x >= -b && x < w + b && y >= -b && y < h + b)) {
    if (cell) *cell = -1;
    return -1.0f;
  }
  if (x < 0 || x >= w || y < 0 || y >= h) {  // white border
    if (cell) *cell = 0;
    return 1.0f;
  }
  const int sx = std::min(static_cast<int>(x / s.square_size_m), s.squares_x - 1);
  const int sy = std::min(static_cast<int>(y / s.square_size_m), s.squares_y - 1);
  const long square = static_cast<long>(sy) * s.squares_x + sx;
  if ((sx + sy) % 2 == 0) {
    if (cell) *cell = 1 + square;
    return 0.0f;
  }
  if (s.type == BoardType::kCharuco) {
    const double off = (s.square_size_m - s.marker_size_m) / 2;
    const double mx = x - sx * s.square_size_m - off, my = y - sy * s.square_size_m - off;
    if (mx >= 0 && mx < s.marker_size_m && my >= 0 && my < s.marker_size_m) {
      const int n = impl_->bits_side;
      const int c = std::min(static_cast<int>(mx / s.marker_size_m * n), n - 1);
      const int r = std::min(static_cast<int>(my / s.marker_size_m * n), n - 1);
      const int id = impl_->marker_of_square[static_cast<std::size_t>(square)];
      // cells of one marker get distinct ids even when equal in colour: an edge-free test
      // would otherwise need neighbour colours
      if (cell) *cell = 1 + static_cast<long>(s.squares_x) * s.squares_y + (static_cast<long>(id) * n + r) * n + c;
      return impl_->marker_cells[static_cast<std::size_t>(id)][static_cast<std::size_t>(r * n + c)] ? 1.0f : 0.0f;
    }
  }
  if (cell) *cell = 1 + square;
  return 1.0f;
}

Image8 renderBoard(const BoardSpec& spec, int pixels_per_square) {
  const BoardTexture tex(spec);
  const int w = (spec.squares_x + 2) * pixels_per_square, h = (spec.squares_y + 2) * pixels_per_square;
  Image8 img(w, h, 1);
  const double m_per_px = spec.square_size_m / pixels_per_square;
  constexpr int kSub = 4;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float sum = 0;
      for (int sy = 0; sy < kSub; ++sy)
        for (int sx = 0; sx < kSub; ++sx) {
          const double bx = (x + (sx + 0.5) / kSub) * m_per_px - spec.borderM();
          const double by = (y + (sy + 0.5) / kSub) * m_per_px - spec.borderM();
          sum += std::max(0.0f, tex.albedo(bx, by));
        }
      img.at(x, y) = static_cast<std::uint8_t>(std::lround(255.0f * sum / (kSub * kSub)));
    }
  return img;
}

}  // namespace tangent::calib
