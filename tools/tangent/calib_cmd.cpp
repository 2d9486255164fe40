// `tangent calib board|synth|intrinsics|handeye|extrinsics`: calibration targets, a synthetic
// demo dataset with known answers, and the three calibrations perception needs (K, the camera
// on or beside the robot, several fixed cameras relative to each other and to the base).
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <set>

#include "cli_common.hpp"
#include "tangent/calib.hpp"
#include "tangent/perception/scene_description.hpp"

namespace tangent::tools {
namespace {

using namespace tangent::calib;
namespace fs = std::filesystem;

// ---- small helpers

// every problem, one "tangent: error: FILE:LINE:COLUMN: key: why" line each, and exit 1
[[noreturn]] void failAll(const Diagnostics& errors) {
  std::string lines;
  for (const auto& d : errors) lines += (lines.empty() ? "" : "\ntangent: error: ") + d.str();
  fail(lines);
}

// the value, or every problem and exit 1
template <class T>
T orFail(Result<T> r) {
  if (!r) failAll(r.errors());
  return std::move(r).value();
}

// the same for a solver, whose problems name no file: they are reported at `file` (the input
// that did not give a solution), as "FILE:0:0: why"
template <class T>
T orFailAt(Result<T> r, const std::string& file) {
  if (!r) {
    Diagnostics errors = r.errors();
    for (auto& d : errors)
      if (d.file.empty()) d.file = file;
    failAll(errors);
  }
  return std::move(r).value();
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// a failed write, named by the option that asked for the file: "PATH:0:0: -o: why"
[[noreturn]] void failWrite(Diagnostics errors, const std::string& option) {
  for (auto& d : errors)
    if (d.key.empty()) d.key = option;
  failAll(errors);
}

void writeText(const std::string& path, const std::string& text, const std::string& option) {
  if (Diagnostics errors = writeTextAtomic(path, text); !errors.empty()) failWrite(std::move(errors), option);
}

void writeImage(const std::string& path, const Image8& image, const std::string& option) {
  if (Diagnostics errors = writePng(path, image); !errors.empty()) failWrite(std::move(errors), option);
}

// refuse an output whose folder is missing before any work, not after it
void checkOutput(const std::string& path, const std::string& option) {
  if (path.empty()) return;
  const fs::path p(path);
  std::error_code ec;
  if (p.has_parent_path() && !fs::is_directory(p.parent_path(), ec))
    fail(path + ":0:0: " + option + ": folder does not exist: " + p.parent_path().string());
  if (fs::is_directory(p, ec)) fail(path + ":0:0: " + option + ": is a folder, expected a file name");
}

std::string replaceExtension(const std::string& path, const std::string& ext) {
  return fs::path(path).replace_extension(ext).string();
}

std::string stemSuffixed(const std::string& path, const std::string& suffix_and_ext) {
  const fs::path p(path);
  return (p.parent_path() / (p.stem().string() + suffix_and_ext)).string();
}

BoardSpec readBoard(const std::string& path) { return orFail(readBoardSpec(path)); }

CameraModel readCamera(const std::string& path) { return orFail(readIntrinsics(path)); }

// detection of one image file, with the decode error as the reason when it cannot be read
BoardDetection detectFile(const BoardSpec& board, const std::string& path, const DetectOptions& options) {
  const auto img = readGrayImage(path);
  if (!img) {
    BoardDetection d;
    d.image = path;
    d.reason = img.error().message;
    return d;
  }
  return detectBoard(board, *img, options, path);
}

std::vector<BoardDetection> detectAll(const BoardSpec& board, const std::vector<std::string>& paths,
                                      const DetectOptions& options) {
  std::vector<BoardDetection> out;
  Progress progress(static_cast<int>(paths.size()));
  for (std::size_t i = 0; i < paths.size(); ++i) {
    progress.step(static_cast<int>(i), "detecting the board in " + fs::path(paths[i]).filename().string());
    out.push_back(detectFile(board, paths[i], options));
  }
  return out;
}

void printSkipped(const std::vector<BoardDetection>& detections) {
  int skipped = 0;
  for (const auto& d : detections)
    if (!d.ok) ++skipped;
  if (!skipped) return;
  std::cout << "skipped " << skipped << " image" << (skipped > 1 ? "s" : "") << ":\n";
  for (const auto& d : detections)
    if (!d.ok) std::cout << "  " << fs::path(d.image).filename().string() << ": " << d.reason << "\n";
}

// a scene.yaml holding just these cameras (no objects), written by the scene writer itself so it
// is exactly what `tangent scene` reads
std::string sceneWithCameras(const std::vector<CameraModel>& cameras, double depth_scale_m, const std::string& frame) {
  perception::SceneDescription scene;
  for (const auto& m : cameras) {
    perception::SceneCamera c;
    c.model = m;
    c.depth_scale_m = depth_scale_m;
    scene.cameras.push_back(c);
  }
  scene.frames = {frame};
  return perception::writeSceneDescription(scene);
}

HandEyeSetup parseSetup(const std::string& s) {
  return s == "eye-in-hand" ? HandEyeSetup::kEyeInHand : HandEyeSetup::kEyeToHand;
}

// ---- tangent calib board

struct BoardOptions {
  std::string type = "charuco", squares = "9x7", dictionary = "DICT_5X5_100", output;
  double square_size_m = 0.03, marker_size_m = 0.022;
  int pixels_per_square = 100;
};

BoardSpec specFromOptions(const BoardOptions& o) {
  BoardSpec s;
  s.type = o.type == "chessboard" ? BoardType::kChessboard : BoardType::kCharuco;
  int x = 0, y = 0;
  char sep = 0, extra = 0;
  if (std::sscanf(o.squares.c_str(), "%d%c%d%c", &x, &sep, &y, &extra) != 3 || sep != 'x')
    fail("--squares: expected COLUMNSxROWS (squares, e.g. 9x7), got '" + o.squares + "'");
  s.squares_x = x;
  s.squares_y = y;
  s.square_size_m = o.square_size_m;
  s.marker_size_m = s.type == BoardType::kCharuco ? o.marker_size_m : 0;
  s.dictionary = o.dictionary;
  if (const std::string why = s.check(); !why.empty()) fail("board: " + why);
  return s;
}

void runBoard(const BoardOptions& o) {
  const BoardSpec spec = specFromOptions(o);
  if (fs::path(o.output).extension() != ".png") fail(o.output + ":0:0: -o: the picture must be a .png file");
  checkOutput(o.output, "-o");
  const std::string spec_path = replaceExtension(o.output, ".yaml");
  const Image8 img = renderBoard(spec, o.pixels_per_square);
  const double dpi = o.pixels_per_square / (spec.square_size_m / 0.0254);
  const std::string note = "picture: " + fs::path(o.output).filename().string() + ", " + std::to_string(img.width) + " x " +
                           std::to_string(img.height) + " px, " + std::to_string(o.pixels_per_square) +
                           " px per square\nprint at " + fmt("%.2f", dpi) + " dpi (no scaling) for " +
                           fmt("%.1f", spec.square_size_m * 1000) +
                           " mm squares; measure a square after printing and correct square_size if it differs";
  writeImage(o.output, img, "-o");
  writeText(spec_path, writeBoardSpec(spec, note), "-o");
  std::cout << toString(spec.type) << " board " << spec.squares_x << "x" << spec.squares_y << " squares of "
            << fmt("%.1f", spec.square_size_m * 1000) << " mm";
  if (spec.type == BoardType::kCharuco)
    std::cout << ", markers " << fmt("%.1f", spec.marker_size_m * 1000) << " mm from " << spec.dictionary;
  std::cout << ", " << spec.cornerCount() << " inner corners\n";
  std::cout << "print at " << fmt("%.2f", dpi) << " dpi for true scale (" << fmt("%.1f", img.width / dpi * 25.4) << " x "
            << fmt("%.1f", img.height / dpi * 25.4) << " mm)\n";
  std::cout << "wrote " << o.output << "\nwrote " << spec_path << "\n";
}

// ---- tangent calib synth

struct SynthOptions {
  std::string board, output, setup = "eye-to-hand", model = "pinhole";
  int views = 18, frames = 10, cameras = 3;
  double noise = 2.0, blur_px = 0.6;
  unsigned seed = 1;
};

void runSynth(const SynthOptions& o) {
  const BoardSpec board = readBoard(o.board);
  std::error_code ec;
  fs::create_directories(o.output, ec);
  if (ec) fail(o.output + ":0:0: -o: cannot create folder: " + ec.message());
  for (const char* sub : {"intrinsics", "handeye", "extrinsics"}) fs::create_directories(fs::path(o.output) / sub, ec);
  const fs::path root(o.output);
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const BoardTexture tex(board);

  // the camera under test: a 640x480 lens with visible barrel distortion, or a 848x800 fisheye
  // of about 160 degrees (the parameters of a typical tracking camera)
  const bool fisheye = o.model == "fisheye";
  CameraModel cam;
  cam.name = "cam0";
  if (fisheye) {
    cam.width = 848;
    cam.height = 800;
    cam.K << 286.2, 0, 421.6, 0, 286.4, 399.3, 0, 0, 1;
    cam.distortion_model = DistortionModel::kFisheye;
    cam.distortion = {-0.0081, 0.0452, -0.0418, 0.0079, 0.0};
  } else {
    cam.width = 640;
    cam.height = 480;
    cam.K << 602.0, 0, 322.5, 0, 598.5, 238.25, 0, 0, 1;
    cam.distortion_model = DistortionModel::kPlumbBob;
    cam.distortion = {-0.12, 0.08, 0.0008, -0.0005, 0.0};
  }
  auto options = [&](unsigned salt) {
    SyntheticOptions s;
    s.noise_sigma = o.noise;
    s.blur_sigma_px = o.blur_px;
    s.light_gradient = 0.5 * uni(rng);
    s.light_angle_rad = 2 * M_PI * uni(rng);
    s.seed = o.seed * 7919u + salt;
    return s;
  };
  auto name = [](int i) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%03d.png", i);
    return std::string(buf);
  };
  const int total = o.views + 1 + o.views + o.cameras * o.frames;
  Progress progress(total);
  int done = 0;

  // intrinsics: board views plus one without a board, to show how a useless image is reported
  // the fisheye's short focal length makes the board small, and its edge squeezes it: closer and
  // less tilted
  const auto views = sampleBoardViews(board, cam, o.views, fisheye ? 0.18 : 0.35, fisheye ? 0.32 : 0.75, 45 * M_PI / 180, 5, rng);
  if (static_cast<int>(views.size()) < o.views)
    fail(o.board + ":0:0: board too large to fit the " + std::to_string(cam.width) + "x" + std::to_string(cam.height) +
         " synthetic camera");
  for (int i = 0; i < o.views; ++i) {
    progress.step(done++, "rendering intrinsics/" + name(i));
    writeImage((root / "intrinsics" / name(i)).string(), renderBoardView(tex, cam, views[static_cast<std::size_t>(i)], options(static_cast<unsigned>(i))), "-o");
  }
  progress.step(done++, "rendering intrinsics/no_board.png");
  writeImage((root / "intrinsics" / "no_board.png").string(),
             renderBoardView(tex, cam, Eigen::Isometry3d(Eigen::Translation3d(0, 0, -1.0)), options(9999)), "-o");
  writeText((root / "camera_truth.yaml").string(), writeIntrinsics(cam, IntrinsicsFormat::kTangent), "-o");

  // hand-eye: robot poses with exact images
  const bool in_hand = o.setup == "eye-in-hand";
  const HandEyeScene he = makeHandEyeScene(board, cam, in_hand, o.views, rng);
  std::vector<RobotPose> poses;
  for (std::size_t i = 0; i < he.T_camera_board.size(); ++i) {
    progress.step(done++, "rendering handeye/" + name(static_cast<int>(i)));
    writeImage((root / "handeye" / name(static_cast<int>(i))).string(),
               renderBoardView(tex, cam, he.T_camera_board[i], options(1000 + static_cast<unsigned>(i))), "-o");
    poses.push_back({name(static_cast<int>(i)), he.T_base_gripper[i], 0, 0});
  }
  writeText((root / "handeye" / "poses.yaml").string(), writePoses(poses), "-o");
  HandEyeCalibration truth;
  truth.setup = in_hand ? HandEyeSetup::kEyeInHand : HandEyeSetup::kEyeToHand;
  truth.X = he.X;
  truth.Y = he.Y;
  truth.views = static_cast<int>(poses.size());
  writeText((root / "handeye_truth.yaml").string(), "# ground truth of the synthetic hand-eye scene\n" + writeHandEye(truth), "-o");

  // extrinsics: fixed cameras, cam0 the hand-eye camera when it is fixed (eye-to-hand), so its
  // hand-eye result chains the others to the base
  MultiCameraScene mc = makeMultiCameraScene(board, o.cameras, o.frames, rng);
  if (!in_hand) {
    const Eigen::Isometry3d G = he.X * mc.T_base_camera[0].inverse();
    for (auto& T : mc.T_base_camera) T = G * T;
    for (auto& T : mc.T_base_board) T = G * T;
  }
  std::vector<CameraModel> truth_cameras;
  for (int c = 0; c < o.cameras; ++c) {
    CameraModel m = cam;
    m.name = "cam" + std::to_string(c);
    if (c > 0) {  // other (ordinary) lenses for the other cameras
      m.width = 640;
      m.height = 480;
      m.distortion_model = DistortionModel::kPlumbBob;
      m.K(0, 0) = 600 + 25 * c;
      m.K(1, 1) = 600 + 25 * c + 0.5;
      m.K(0, 2) = 318 + 3 * c;
      m.K(1, 2) = 238.25;
      m.distortion = {-0.05 * c, 0.02 * c, 0, 0, 0};
    }
    m.T_base_camera = mc.T_base_camera[static_cast<std::size_t>(c)];
    fs::create_directories(root / "extrinsics" / m.name, ec);
    writeText((root / "extrinsics" / (m.name + ".yaml")).string(), writeIntrinsics(m, IntrinsicsFormat::kTangent), "-o");
    for (int f = 0; f < o.frames; ++f) {
      progress.step(done++, "rendering extrinsics/" + m.name + "/" + name(f));
      const Eigen::Isometry3d T_camera_board = m.T_base_camera.inverse() * mc.T_base_board[static_cast<std::size_t>(f)];
      writeImage((root / "extrinsics" / m.name / name(f)).string(),
                 renderBoardView(tex, m, T_camera_board, options(2000 + static_cast<unsigned>(100 * c + f))), "-o");
    }
    truth_cameras.push_back(m);
  }
  writeText((root / "extrinsics_truth.yaml").string(),
            "# ground truth of the synthetic multi-camera scene\n" + sceneWithCameras(truth_cameras, 0.001, "000000"), "-o");
  std::cout << "wrote " << o.views + 1 << " intrinsics images, " << poses.size() << " hand-eye images with poses ("
            << o.setup << "), " << o.cameras << " x " << o.frames << " extrinsics images and the ground truth to "
            << o.output << "\n";
}

// ---- tangent calib intrinsics

struct IntrinsicsCli {
  std::string images, board, model = "pinhole", output, opencv, ros, coverage, name;
  int min_views = 5;
  double max_blur_px = 4.0;
  bool fix_k3 = false;
};

void runIntrinsics(const IntrinsicsCli& o) {
  const BoardSpec board = readBoard(o.board);
  const std::string coverage = o.coverage.empty() ? stemSuffixed(o.output, "_coverage.png") : o.coverage;
  for (const auto& [path, opt] : {std::pair{o.output, "-o"}, {o.opencv, "--opencv"}, {o.ros, "--ros"}, {coverage, "--coverage"}})
    checkOutput(path, opt);
  const auto paths = orFail(listImages(o.images));
  DetectOptions detect;
  detect.max_edge_width_px = o.max_blur_px;
  const auto detections = detectAll(board, paths, detect);
  IntrinsicsOptions options;
  options.model = o.model == "fisheye" ? DistortionModel::kFisheye : DistortionModel::kPlumbBob;
  options.min_views = o.min_views;
  options.fix_k3 = o.fix_k3;
  printSkipped(detections);
  const IntrinsicsResult cal = orFail(calibrateIntrinsics(board, detections, options, o.images));
  CameraModel cam = cal.camera;
  cam.name = o.name.empty() ? fs::path(o.output).stem().string() : o.name;
  std::cout << "per-view reprojection error (RMS, px):\n";
  for (const auto& v : cal.views)
    std::cout << "  " << fs::path(v.image).filename().string() << "  " << fmt("%.4f", v.rms_px) << "  (" << v.corners
              << " corners)\n";
  std::cout << "views used: " << cal.views.size() << " of " << detections.size() << "\n";
  std::cout << "fx " << fmt("%.3f", cam.fx()) << "  fy " << fmt("%.3f", cam.fy()) << "  cx " << fmt("%.3f", cam.cx())
            << "  cy " << fmt("%.3f", cam.cy()) << "\n";
  std::cout << (cam.distortion_model == DistortionModel::kFisheye ? "fisheye distortion (k1 k2 k3 k4):"
                                                                    : "distortion (k1 k2 p1 p2 k3):");
  for (int k = 0; k < cam.coefficientCount(); ++k) std::cout << " " << fmt("%.6f", cam.distortion[static_cast<std::size_t>(k)]);
  std::cout << "\nRMS reprojection error: " << fmt("%.4f", cal.rms_px) << " px\n";
  writeText(o.output, writeIntrinsics(cam, IntrinsicsFormat::kTangent), "-o");
  std::cout << "wrote " << o.output << "\n";
  if (!o.opencv.empty()) {
    writeText(o.opencv, writeIntrinsics(cam, IntrinsicsFormat::kOpenCv), "--opencv");
    std::cout << "wrote " << o.opencv << "\n";
  }
  if (!o.ros.empty()) {
    writeText(o.ros, writeIntrinsics(cam, IntrinsicsFormat::kRosCameraInfo), "--ros");
    std::cout << "wrote " << o.ros << "\n";
  }
  std::vector<BoardDetection> used;
  for (const auto& d : detections)
    if (d.ok) used.push_back(d);
  writeImage(coverage, coveragePicture(cam.width, cam.height, used), "--coverage");
  std::cout << "wrote " << coverage << "\n";
}

// ---- tangent calib handeye

struct HandEyeCli {
  std::string images, poses, intrinsics, board, setup, method = "park", output;
  double max_blur_px = 4.0;
};

void runHandEye(const HandEyeCli& o) {
  const BoardSpec board = readBoard(o.board);
  if (!board.poseUnambiguous())
    fail(o.board + ":0:0: squares: a chessboard with " + std::to_string(board.cornersX()) + " x " +
         std::to_string(board.cornersY()) +
         " inner corners looks the same turned by 180 degrees, so its pose is ambiguous; use one odd and one even "
         "corner count, or a charuco board");
  const CameraModel cam = readCamera(o.intrinsics);
  const auto poses = orFail(readPoses(o.poses));
  checkOutput(o.output, "-o");
  std::vector<HandEyeMethod> methods;
  if (o.method == "all") {
    methods = allHandEyeMethods();
  } else {
    HandEyeMethod m{};
    if (!parseHandEyeMethod(o.method, &m)) fail("--method: unknown method '" + o.method + "'");
    methods.push_back(m);
  }
  // every pose needs its image and every image its pose
  const auto paths = orFail(listImages(o.images));
  std::set<std::string> names;
  for (const auto& p : paths) names.insert(fs::path(p).filename().string());
  std::set<std::string> posed;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto& p = poses[i];
    posed.insert(p.image);
    if (!names.count(p.image))
      fail(o.poses + ":" + std::to_string(p.line) + ":" + std::to_string(p.column) + ": poses[" + std::to_string(i) +
           "].image: no image '" + p.image + "' in " + o.images);
  }
  for (const auto& n : names)
    if (!posed.count(n))
      fail((fs::path(o.images) / n).string() + ":0:0: image has no robot pose in " + o.poses +
           " (robot poses and images must pair up)");
  DetectOptions detect;
  detect.max_edge_width_px = o.max_blur_px;
  std::vector<std::string> pose_paths;
  for (const auto& p : poses) pose_paths.push_back((fs::path(o.images) / p.image).string());
  auto detections = detectAll(board, pose_paths, detect);
  std::vector<Eigen::Isometry3d> T_base_gripper, T_camera_board;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    auto& d = detections[i];
    if (!d.ok) continue;
    if (d.width != cam.width || d.height != cam.height)
      fail(d.image + ":0:0: image is " + std::to_string(d.width) + "x" + std::to_string(d.height) + " but " + o.intrinsics +
           " is " + std::to_string(cam.width) + "x" + std::to_string(cam.height));
    Eigen::Isometry3d T;
    double rms = 0;
    if (!boardPose(board, cam, d, &T, &rms)) {
      d.ok = false;
      d.reason = "board pose (PnP) failed";
      continue;
    }
    T_base_gripper.push_back(poses[i].T_base_gripper);
    T_camera_board.push_back(T);
  }
  printSkipped(detections);
  const HandEyeSetup setup = parseSetup(o.setup);
  std::vector<HandEyeResult> results;
  for (auto m : methods) {
    results.push_back(orFailAt(solveHandEye(setup, T_base_gripper, T_camera_board, m), o.poses));
  }
  const char* x_name = setup == HandEyeSetup::kEyeInHand ? "T_gripper_camera" : "T_base_camera";
  std::cout << o.setup << ", " << T_base_gripper.size() << " views; residual = how far each view's board pose is from the mean\n";
  std::cout << "  method       rot rms [deg]  rot max [deg]  trans rms [mm]  trans max [mm]\n";
  std::size_t best = 0;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const auto& r = results[k];
    char line[160];
    std::snprintf(line, sizeof line, "  %-11s  %13.4f  %13.4f  %14.3f  %14.3f\n", toString(r.method), r.rms_rotation_deg,
                  r.max_rotation_deg, r.rms_translation_mm, r.max_translation_mm);
    std::cout << line;
    if (r.rms_translation_mm < results[best].rms_translation_mm) best = k;
  }
  if (results.size() > 1) {
    const MethodSpread s = methodSpread(results);
    std::cout << "spread between methods (largest pairwise difference of " << x_name << "): " << fmt("%.4f", s.rotation_deg)
              << " deg, " << fmt("%.3f", s.translation_mm) << " mm\n";
    std::cout << "using " << toString(results[best].method) << " (smallest translation residual)\n";
  }
  const HandEyeResult& r = results[best];
  std::cout << x_name << ":\n";
  for (int row = 0; row < 4; ++row) {
    std::cout << " ";
    for (int c = 0; c < 4; ++c) std::cout << " " << fmt("% .6f", r.X.matrix()(row, c));
    std::cout << "\n";
  }
  HandEyeCalibration out;
  out.setup = setup;
  out.method = r.method;
  out.X = r.X;
  out.Y = r.Y;
  out.views = static_cast<int>(T_base_gripper.size());
  out.rms_rotation_deg = r.rms_rotation_deg;
  out.rms_translation_mm = r.rms_translation_mm;
  writeText(o.output, writeHandEye(out), "-o");
  std::cout << "wrote " << o.output << "\n";
}

// ---- tangent calib extrinsics

struct ExtrinsicsCli {
  std::vector<std::string> cameras, intrinsics;
  std::string images, board, handeye, reference, output, frames = "000000";
  double depth_scale = 0.001, max_blur_px = 4.0;
  int min_shared = 3;
};

void runExtrinsics(const ExtrinsicsCli& o) {
  const BoardSpec board = readBoard(o.board);
  if (!board.poseUnambiguous())
    fail(o.board + ":0:0: squares: this chessboard's pose is ambiguous under a 180 degree turn; use a charuco board");
  if (o.cameras.size() < 2) fail("--cameras: give at least two camera names, e.g. --cameras left,right");
  if (o.intrinsics.size() != o.cameras.size())
    fail("--intrinsics: give one intrinsics file per camera (" + std::to_string(o.cameras.size()) + "), got " +
         std::to_string(o.intrinsics.size()));
  std::set<std::string> unique;
  for (const auto& c : o.cameras) {
    if (c.empty() || c.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != std::string::npos)
      fail("--cameras: camera name '" + c + "' must be a plain folder name (letters, digits, _ and -)");
    if (!unique.insert(c).second) fail("--cameras: camera '" + c + "' is listed twice");
  }
  int reference = 0;
  if (!o.reference.empty()) {
    reference = -1;
    for (std::size_t i = 0; i < o.cameras.size(); ++i)
      if (o.cameras[i] == o.reference) reference = static_cast<int>(i);
    if (reference < 0) fail("--reference: '" + o.reference + "' is not one of --cameras");
  }
  const HandEyeCalibration he = orFail(readHandEye(o.handeye));
  if (he.setup != HandEyeSetup::kEyeToHand)
    fail(o.handeye + ":0:0: setup: an eye-in-hand result (T_gripper_camera) moves with the robot; the fixed "
         "reference camera needs its eye-to-hand T_base_camera");
  checkOutput(o.output, "-o");
  // frames: the union of the image names over the cameras' folders
  std::vector<CameraViews> views(o.cameras.size());
  std::vector<std::map<std::string, std::string>> files(o.cameras.size());
  std::set<std::string> frame_names;
  for (std::size_t c = 0; c < o.cameras.size(); ++c) {
    views[c].name = o.cameras[c];
    views[c].camera = readCamera(o.intrinsics[c]);
    for (const auto& p : orFail(listImages((fs::path(o.images) / o.cameras[c]).string()))) {
      files[c][fs::path(p).stem().string()] = p;
      frame_names.insert(fs::path(p).stem().string());
    }
  }
  DetectOptions detect;
  detect.max_edge_width_px = o.max_blur_px;
  Progress progress(static_cast<int>(frame_names.size() * o.cameras.size()));
  int step = 0;
  for (std::size_t c = 0; c < o.cameras.size(); ++c)
    for (const auto& f : frame_names) {
      progress.step(step++, "detecting the board in " + o.cameras[c] + "/" + f);
      const auto it = files[c].find(f);
      BoardDetection d;
      if (it == files[c].end()) {
        d.image = (fs::path(o.images) / o.cameras[c] / f).string();
        d.reason = "no image from this camera";
      } else {
        d = detectFile(board, it->second, detect);
        if (d.ok && (d.width != views[c].camera.width || d.height != views[c].camera.height))
          fail(d.image + ":0:0: image is " + std::to_string(d.width) + "x" + std::to_string(d.height) + " but " +
               o.intrinsics[c] + " is " + std::to_string(views[c].camera.width) + "x" + std::to_string(views[c].camera.height));
      }
      views[c].detections.push_back(std::move(d));
    }
  for (const auto& v : views) printSkipped(v.detections);
  const ExtrinsicsResult e = orFailAt(calibrateExtrinsics(board, views, reference, o.min_shared), o.images);
  const Eigen::Isometry3d T_base_reference = he.X;
  std::cout << e.frames_used << " frames seen by two or more cameras; reference " << o.cameras[static_cast<std::size_t>(reference)]
            << " placed in the base frame by " << o.handeye << "\n";
  std::cout << "  camera        frames  rms [px]  position in base [m]\n";
  std::vector<CameraModel> calibrated;
  for (std::size_t c = 0; c < o.cameras.size(); ++c) {
    const Eigen::Isometry3d T_base_camera = T_base_reference * e.T_reference_camera[c];
    char line[200];
    std::snprintf(line, sizeof line, "  %-12s  %6d  %8.4f  % .4f % .4f % .4f\n", o.cameras[c].c_str(), e.frames_seen[c],
                  e.rms_px[c], T_base_camera.translation().x(), T_base_camera.translation().y(),
                  T_base_camera.translation().z());
    std::cout << line;
    CameraModel m = views[c].camera;
    m.name = o.cameras[c];
    m.T_base_camera = T_base_camera;
    calibrated.push_back(m);
  }
  const std::string origin = "# cameras from tangent calib extrinsics (" + std::to_string(e.frames_used) +
                             " shared frames, reference " + o.cameras[static_cast<std::size_t>(reference)] + " via " +
                             fs::path(o.handeye).filename().string() +
                             "); edit the list of frames to fuse to match the scene folder\n";
  writeText(o.output, origin + sceneWithCameras(calibrated, o.depth_scale, o.frames), "-o");
  std::cout << "wrote " << o.output << "\n";
}

// ---- registration

void addCalibCommand(CLI::App& app) {
  auto* calib = app.add_subcommand("calib", "Calibration: printable boards, intrinsics, hand-eye, multi-camera extrinsics");
  calib->require_subcommand(1);
  const std::vector<std::string> dictionaries = {"DICT_4X4_50",  "DICT_4X4_100", "DICT_4X4_250", "DICT_4X4_1000",
                                                 "DICT_5X5_50",  "DICT_5X5_100", "DICT_5X5_250", "DICT_5X5_1000",
                                                 "DICT_6X6_50",  "DICT_6X6_100", "DICT_6X6_250", "DICT_6X6_1000",
                                                 "DICT_7X7_50",  "DICT_7X7_100", "DICT_7X7_250", "DICT_7X7_1000",
                                                 "DICT_ARUCO_ORIGINAL"};

  auto bo = std::make_shared<BoardOptions>();
  auto* board = calib->add_subcommand(
      "board", "Render a printable calibration target (PNG) and write its spec (tangent/board YAML) beside it");
  board->add_option("--type", bo->type, "charuco or chessboard")->check(CLI::IsMember({"charuco", "chessboard"}))->capture_default_str();
  board->add_option("--squares", bo->squares, "squares as COLUMNSxROWS")->capture_default_str();
  board->add_option("--square-size", bo->square_size_m, "edge of one square (m)")->check(finiteRange(1e-4, 10.0))->capture_default_str();
  board->add_option("--marker-size", bo->marker_size_m, "edge of one ArUco marker (m, charuco)")->check(finiteRange(1e-4, 10.0))->capture_default_str();
  board->add_option("--dictionary", bo->dictionary, "ArUco dictionary (charuco)")->check(CLI::IsMember(dictionaries))->capture_default_str();
  board->add_option("--pixels-per-square", bo->pixels_per_square, "resolution of the picture")->check(CLI::Range(10, 1000))->capture_default_str();
  board->add_option("-o,--output", bo->output, "picture to write (.png); the spec goes to the same name with .yaml")->required();
  board->callback([bo] { runBoard(*bo); });

  auto so = std::make_shared<SynthOptions>();
  auto* synth = calib->add_subcommand(
      "synth", "Generate a synthetic calibration dataset with known answers: intrinsics views, hand-eye views with robot "
               "poses, multi-camera views, and the ground truth");
  synth->add_option("--board", so->board, "board spec (tangent/board YAML, from `tangent calib board`)")->required();
  synth->add_option("-o,--output", so->output, "folder to fill")->required();
  synth->add_option("--model", so->model, "the calibrated camera: pinhole 640x480 or fisheye 848x800")
      ->check(CLI::IsMember({"pinhole", "fisheye"}))
      ->capture_default_str();
  synth->add_option("--setup", so->setup, "hand-eye setup")->check(CLI::IsMember({"eye-in-hand", "eye-to-hand"}))->capture_default_str();
  synth->add_option("--views", so->views, "intrinsics and hand-eye views")->check(CLI::Range(3, 200))->capture_default_str();
  synth->add_option("--cameras", so->cameras, "fixed cameras for extrinsics")->check(CLI::Range(2, 8))->capture_default_str();
  synth->add_option("--frames", so->frames, "simultaneous frames for extrinsics")->check(CLI::Range(2, 200))->capture_default_str();
  synth->add_option("--noise", so->noise, "sensor noise (grey levels, Gaussian sigma)")->check(finiteRange(0.0, 50.0))->capture_default_str();
  synth->add_option("--blur", so->blur_px, "defocus (Gaussian sigma, px)")->check(finiteRange(0.0, 10.0))->capture_default_str();
  synth->add_option("--seed", so->seed, "random seed")->capture_default_str();
  synth->callback([so] { runSynth(*so); });

  auto io = std::make_shared<IntrinsicsCli>();
  auto* intr = calib->add_subcommand(
      "intrinsics", "Camera intrinsics (K and plumb-bob or fisheye distortion) from board images (OpenCV calibrateCamera, "
                     "cv::fisheye::calibrate)");
  intr->add_option("--images", io->images, "folder of board images (.png .jpg .bmp .tif)")->required();
  intr->add_option("--board", io->board, "board spec (tangent/board YAML)")->required();
  intr->add_option("--model", io->model,
                   "pinhole (plumb-bob distortion, calibrateCamera) or fisheye (Kannala-Brandt k1..k4, "
                   "cv::fisheye::calibrate)")
      ->check(CLI::IsMember({"pinhole", "fisheye"}))
      ->capture_default_str();
  intr->add_option("-o,--output", io->output, "camera file to write (tangent/camera YAML)")->required();
  intr->add_option("--opencv", io->opencv, "also write OpenCV FileStorage YAML");
  intr->add_option("--ros", io->ros, "also write ROS camera_info YAML");
  intr->add_option("--coverage", io->coverage, "coverage picture of all detected corners (default: <output>_coverage.png)");
  intr->add_option("--name", io->name, "camera name in the file (default: the output's stem)");
  intr->add_option("--min-views", io->min_views, "fewest usable views accepted")->check(CLI::Range(3, 1000))->capture_default_str();
  intr->add_option("--max-blur", io->max_blur_px, "refuse images whose board edges are wider than this (px)")
      ->check(finiteRange(0.5, 100.0))->capture_default_str();
  intr->add_flag("--fix-k3", io->fix_k3, "do not estimate k3 (pinhole) or k3 and k4 (fisheye): narrow lenses, few views");
  intr->callback([io] { runIntrinsics(*io); });

  auto ho = std::make_shared<HandEyeCli>();
  auto* he = calib->add_subcommand(
      "handeye", "Hand-eye calibration: T_gripper_camera (eye-in-hand) or T_base_camera (eye-to-hand) from board images "
                 "and robot poses (OpenCV calibrateHandEye / calibrateRobotWorldHandEye)");
  he->add_option("--images", ho->images, "folder of board images")->required();
  he->add_option("--poses", ho->poses, "robot poses (tangent/poses YAML: image + T_base_gripper per view)")->required();
  he->add_option("--intrinsics", ho->intrinsics, "camera intrinsics (tangent/camera, OpenCV or ROS YAML)")->required();
  he->add_option("--board", ho->board, "board spec (tangent/board YAML)")->required();
  he->add_option("--setup", ho->setup, "where the camera is")->check(CLI::IsMember({"eye-in-hand", "eye-to-hand"}))->required();
  he->add_option("--method", ho->method, "tsai|park|horaud|andreff|daniilidis (AX=XB), shah|li (AX=ZB), or all")
      ->check(CLI::IsMember({"tsai", "park", "horaud", "andreff", "daniilidis", "shah", "li", "all"}))
      ->capture_default_str();
  he->add_option("-o,--output", ho->output, "result to write (tangent/handeye YAML)")->required();
  he->add_option("--max-blur", ho->max_blur_px, "refuse images whose board edges are wider than this (px)")
      ->check(finiteRange(0.5, 100.0))->capture_default_str();
  he->callback([ho] { runHandEye(*ho); });

  auto eo = std::make_shared<ExtrinsicsCli>();
  auto* ex = calib->add_subcommand(
      "extrinsics", "Poses of several fixed cameras from simultaneous board views, placed in the base frame through one "
                    "camera's eye-to-hand result; writes a scene.yaml with the cameras block");
  ex->add_option("--cameras", eo->cameras, "camera names; images in DIR/<name>/<frame>.png")->required()->delimiter(',');
  ex->add_option("--images", eo->images, "folder with one subfolder per camera")->required();
  ex->add_option("--intrinsics", eo->intrinsics, "intrinsics file per camera, same order as --cameras")->required()->delimiter(',');
  ex->add_option("--board", eo->board, "board spec (tangent/board YAML)")->required();
  ex->add_option("--handeye", eo->handeye, "eye-to-hand result of the reference camera (tangent/handeye YAML)")->required();
  ex->add_option("--reference", eo->reference, "the camera the hand-eye result belongs to (default: the first)");
  ex->add_option("-o,--output", eo->output, "scene file to write (tangent/scene YAML)")->required();
  ex->add_option("--frames", eo->frames, "frame name written into the scene's frames list")->capture_default_str();
  ex->add_option("--depth-scale", eo->depth_scale, "depth_scale written for every camera (m per unit)")
      ->check(finiteRange(1e-7, 1.0))->capture_default_str();
  ex->add_option("--min-shared", eo->min_shared, "frames a camera must share with already placed cameras")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  ex->add_option("--max-blur", eo->max_blur_px, "refuse images whose board edges are wider than this (px)")
      ->check(finiteRange(0.5, 100.0))->capture_default_str();
  ex->callback([eo] { runExtrinsics(*eo); });
}

}  // namespace

static const bool registered = registerCommand("calib", addCalibCommand);

}  // namespace tangent::tools
