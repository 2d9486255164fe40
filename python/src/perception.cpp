// The scene pipeline (from a scene folder, or from numpy arrays of the user's own cameras), camera
// models and files, and hand-eye calibration.
#include <filesystem>
#include <memory>

#include "common.hpp"
#include "tangent/calib/camera_io.hpp"
#include "tangent/calib/camera_model.hpp"
#include "tangent/calib/handeye.hpp"
#include "tangent/perception/bop.hpp"
#include "tangent/perception/pipeline.hpp"
#include "tangent/perception/report.hpp"
#include "tangent/perception/scene_description.hpp"

namespace tangent::python {

using namespace tangent::perception;
namespace calib = tangent::calib;

namespace {

struct PySceneResult {
  SceneResult result;
  std::shared_ptr<SceneDescription> scene;
  std::shared_ptr<std::vector<View>> views;
};

PipelineOptions optionsOr(const std::optional<PipelineOptions>& options) {
  PipelineOptions o = options ? *options : PipelineOptions{};
  if (auto e = checkPipelineOptions(o); !e.empty()) raise(e);
  return o;
}

PySceneResult run(std::shared_ptr<SceneDescription> scene, std::shared_ptr<std::vector<View>> views,
                  const PipelineOptions& options) {
  PySceneResult out;
  {
    py::gil_scoped_release release;  // the pipeline runs on its own worker threads
    auto result = runScenePipeline(*scene, *views, options);
    if (!result) {
      py::gil_scoped_acquire acquire;
      raise(result.errors());
    }
    out.result = std::move(result).value();
  }
  out.scene = std::move(scene);
  out.views = std::move(views);
  return out;
}

py::array_t<double> pointsArray(const Eigen::Matrix3Xd& points) {
  // (N, 3) row-major is the column-major 3 x N layout: one copy into numpy
  py::array_t<double> out({static_cast<py::ssize_t>(points.cols()), py::ssize_t{3}});
  std::copy(points.data(), points.data() + points.size(), out.mutable_data());
  return out;
}

// an (H, W) image argument: C-contiguous, of the expected size
py::array imageArg(const py::handle& object, const std::string& name, int width, int height) {
  if (!py::isinstance<py::array>(object)) throw py::type_error(name + ": expected a numpy array");
  auto a = py::reinterpret_borrow<py::array>(object);
  if (a.ndim() != 2 || a.shape(0) != height || a.shape(1) != width)
    throw py::value_error(name + ": expected shape (" + std::to_string(height) + ", " + std::to_string(width) +
                          ") for its camera, got " + py::str(a.attr("shape")).cast<std::string>());
  if (!(a.flags() & py::array::c_style)) throw py::value_error(name + ": array is not C-contiguous (use numpy.ascontiguousarray)");
  return a;
}

DepthImage depthArg(const py::handle& object, const std::string& name, int width, int height, double depth_scale_m) {
  py::array a = imageArg(object, name, width, height);
  DepthImage d;
  d.width = width;
  d.height = height;
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  d.depth_m.resize(n);
  // one "no measurement" value, as the image readers have: NaN, Inf, 0 and negative depths become 0
  auto store = [&](auto* in, double scale) {
    for (std::size_t i = 0; i < n; ++i) {
      const double z = static_cast<double>(in[i]) * scale;
      d.depth_m[i] = std::isfinite(z) && z > 0 ? static_cast<float>(z) : 0.0f;
    }
  };
  if (py::array_t<float>::check_(a)) {
    store(static_cast<const float*>(a.data()), 1.0);
  } else if (py::array_t<double>::check_(a)) {
    store(static_cast<const double*>(a.data()), 1.0);
  } else if (py::array_t<std::uint16_t>::check_(a)) {
    if (!(depth_scale_m > 0) || !std::isfinite(depth_scale_m)) throw py::value_error("depth_scale_m: must be finite > 0");
    store(static_cast<const std::uint16_t*>(a.data()), depth_scale_m);
  } else {
    throw py::type_error(name + ": expected float32/float64 metres or uint16 depth units, got " +
                         py::str(a.dtype()).cast<std::string>());
  }
  return d;
}

InstanceMask maskArg(const py::handle& object, const std::string& name, int width, int height) {
  py::array a = imageArg(object, name, width, height);
  InstanceMask m;
  m.width = width;
  m.height = height;
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  m.ids.resize(n);
  auto store = [&](auto* in) {
    for (std::size_t i = 0; i < n; ++i) {
      if (in[i] < 0) throw py::value_error(name + ": negative instance id at pixel " + std::to_string(i));
      m.ids[i] = static_cast<std::uint32_t>(in[i]);
    }
  };
  if (py::array_t<std::uint8_t>::check_(a)) {
    store(static_cast<const std::uint8_t*>(a.data()));
  } else if (py::array_t<std::uint16_t>::check_(a)) {
    store(static_cast<const std::uint16_t*>(a.data()));
  } else if (py::array_t<std::uint32_t>::check_(a)) {
    store(static_cast<const std::uint32_t*>(a.data()));
  } else if (py::array_t<std::int32_t>::check_(a)) {
    store(static_cast<const std::int32_t*>(a.data()));
  } else if (py::array_t<std::int64_t>::check_(a)) {
    const auto* in = static_cast<const std::int64_t*>(a.data());
    for (std::size_t i = 0; i < n; ++i)
      if (in[i] > 0xffffffffLL) throw py::value_error(name + ": instance id above 2^32 - 1 at pixel " + std::to_string(i));
    store(in);
  } else {
    throw py::type_error(name + ": expected an integer id image (uint8/16/32, int32/64), got " +
                         py::str(a.dtype()).cast<std::string>());
  }
  return m;
}

py::dict fitDict(const BoxFit& f, ObjectRole role) {
  py::dict d;
  d["id"] = f.id;
  d["name"] = f.name;
  d["role"] = std::string(toString(role));
  d["method"] = std::string(toString(f.source.method));
  d["center_m"] = Eigen::Vector3d(f.box.center_base);
  d["size_m"] = Eigen::Vector3d(f.box.size_m);
  d["R_base_box"] = Eigen::Matrix3d(f.box.R_base_box);
  d["points"] = f.points;
  d["views"] = f.source.views;
  d["valid_depth_share"] = f.source.valid_depth_share;
  d["consistent_depth_share"] = f.source.consistent_depth_share;
  d["completed"] = f.completed;
  d["support_occluded"] = f.support_occluded;
  d["silhouette_growth_m"] = f.silhouette_growth_m;
  return d;
}

void setCameraDistortion(calib::CameraModel& c, const std::string& model, const py::object& coefficients) {
  if (model == "none") {
    c.distortion_model = calib::DistortionModel::kNone;
  } else if (model == "plumb_bob") {
    c.distortion_model = calib::DistortionModel::kPlumbBob;
  } else if (model == "fisheye") {
    c.distortion_model = calib::DistortionModel::kFisheye;
  } else {
    throw py::value_error("distortion_model: 'none', 'plumb_bob' or 'fisheye', not '" + model + "'");
  }
  c.distortion = {};
  if (!coefficients.is_none()) {
    VectorArg d(coefficients, "distortion", -1);
    if (d.size() > 5) throw py::value_error("distortion: at most 5 coefficients");
    for (Eigen::Index i = 0; i < d.size(); ++i) c.distortion[static_cast<std::size_t>(i)] = d.map()[i];
  }
}

std::vector<Eigen::Isometry3d> posesArg(const py::handle& object, const char* name) {
  std::vector<Eigen::Isometry3d> out;
  if (py::isinstance<py::array>(object)) {
    auto a = py::reinterpret_borrow<py::array>(object);
    if (a.ndim() != 3 || a.shape(1) != 4 || a.shape(2) != 4)
      throw py::value_error(std::string(name) + ": expected an (N, 4, 4) array of transforms");
    for (py::ssize_t i = 0; i < a.shape(0); ++i) out.push_back(isometryArg(a[py::int_(i)], name));
  } else {
    for (const auto& item : py::reinterpret_borrow<py::sequence>(object)) out.push_back(isometryArg(item, name));
  }
  return out;
}

}  // namespace

void bindPerception(py::module_& m) {
  py::class_<calib::CameraModel>(m, "Camera",
                                 "A pinhole camera with plumb-bob or fisheye distortion and its pose T_base_camera "
                                 "(camera: x right, y down, z forward).")
      .def(py::init([](std::string name, int width, int height, const py::object& K, const py::object& T_base_camera,
                       const std::string& distortion_model, const py::object& distortion) {
             calib::CameraModel c;
             c.name = std::move(name);
             c.width = width;
             c.height = height;
             c.K = MatrixArg(K, "K", 3, 3).map();
             if (!T_base_camera.is_none()) c.T_base_camera = isometryArg(T_base_camera, "T_base_camera");
             setCameraDistortion(c, distortion_model, distortion);
             if (auto why = c.check(); !why.empty()) raise("camera " + c.name + ": " + why);
             return c;
           }),
           py::arg("name"), py::arg("width"), py::arg("height"), py::arg("K"), py::arg("T_base_camera") = py::none(),
           py::arg("distortion_model") = "none", py::arg("distortion") = py::none())
      .def_static("load", [](const std::string& path) { return take(calib::readIntrinsics(path)); }, py::arg("path"),
                  "Read intrinsics: tangent/camera YAML, OpenCV FileStorage YAML or ROS camera_info YAML.")
      .def("to_yaml", [](const calib::CameraModel& c, const std::string& format) {
             calib::IntrinsicsFormat f = calib::IntrinsicsFormat::kTangent;
             if (format == "opencv") {
               f = calib::IntrinsicsFormat::kOpenCv;
             } else if (format == "ros") {
               f = calib::IntrinsicsFormat::kRosCameraInfo;
             } else if (format != "tangent") {
               throw py::value_error("format: 'tangent', 'opencv' or 'ros', not '" + format + "'");
             }
             return calib::writeIntrinsics(c, f);
           }, py::arg("format") = "tangent")
      .def_readwrite("name", &calib::CameraModel::name)
      .def_readonly("width", &calib::CameraModel::width)
      .def_readonly("height", &calib::CameraModel::height)
      .def_property_readonly("K", [](const calib::CameraModel& c) { return Eigen::Matrix3d(c.K); })
      .def_property_readonly("distortion_model", [](const calib::CameraModel& c) { return std::string(toString(c.distortion_model)); })
      .def_property_readonly("distortion", [](const calib::CameraModel& c) { return c.distortion; })
      .def_property("T_base_camera", [](const calib::CameraModel& c) { return toArray(c.T_base_camera); },
                    [](calib::CameraModel& c, const py::object& T) { c.T_base_camera = isometryArg(T, "T_base_camera"); })
      .def("project", [](const calib::CameraModel& c, const py::object& p_camera) -> py::object {
             const auto uv = c.project(vector3Arg(p_camera, "p_camera"));
             if (!uv) return py::none();
             return py::cast(Eigen::Vector2d(*uv));
           }, py::arg("p_camera"), "pixel (u, v) of a camera-frame point, or None behind the camera")
      .def("unproject", [](const calib::CameraModel& c, const py::object& pixel, double depth_m) {
             const Eigen::Vector2d uv = VectorArg(pixel, "pixel", 2).map();
             if (!std::isfinite(depth_m)) throw py::value_error("depth_m: must be finite");
             return Eigen::Vector3d(c.unproject(uv, depth_m));
           }, py::arg("pixel"), py::arg("depth_m"), "camera-frame point of a pixel at a depth along the optical axis")
      .def("__repr__", [](const calib::CameraModel& c) {
        return "<Camera " + c.name + " " + std::to_string(c.width) + "x" + std::to_string(c.height) + " " +
               toString(c.distortion_model) + ">";
      });

  py::enum_<ObjectRole>(m, "ObjectRole")
      .value("obstacle", ObjectRole::kObstacle)
      .value("target", ObjectRole::kTarget, "grasped: no box is written for it")
      .value("ignore", ObjectRole::kIgnore);

  py::class_<SceneObject>(m, "SceneObject", "An instance id of the masks, named, with its role and extra margin.")
      .def(py::init([](long long id, std::string name, ObjectRole role, double margin_m) {
             if (id <= 0) throw py::value_error("id: instance ids are > 0 (0 is the background)");
             return SceneObject{id, std::move(name), role, margin_m};
           }),
           py::arg("id"), py::arg("name"), py::arg("role") = ObjectRole::kObstacle, py::arg("margin_m") = 0.0)
      .def_readonly("id", &SceneObject::id)
      .def_readonly("name", &SceneObject::name)
      .def_readonly("role", &SceneObject::role)
      .def_readonly("margin_m", &SceneObject::margin_m);

  py::class_<PipelineOptions>(m, "PipelineOptions",
                              "The scene pipeline's options (perception/README.md); the defaults are `tangent scene`'s.")
      .def(py::init<>())
      .def_readwrite("erode_px", &PipelineOptions::erode_px)
      .def_readwrite("object_stride_px", &PipelineOptions::object_stride_px, "1: every object pixel (tangent scene); 2: live")
      .def_readwrite("depth_min_m", &PipelineOptions::depth_min_m)
      .def_readwrite("depth_max_m", &PipelineOptions::depth_max_m)
      .def_readwrite("multiview_consistency", &PipelineOptions::multiview_consistency)
      .def_readwrite("consistency_mask_px", &PipelineOptions::consistency_mask_px)
      .def_readwrite("min_depth_share", &PipelineOptions::min_depth_share,
                     "below this share of consistent depth an object is bounded by its masks' visual hull")
      .def_readwrite("silhouette_cover", &PipelineOptions::silhouette_cover)
      .def_readwrite("voxel_m", &PipelineOptions::voxel_m)
      .def_readwrite("outlier_neighbours", &PipelineOptions::outlier_neighbours)
      .def_readwrite("outlier_stddev", &PipelineOptions::outlier_stddev)
      .def_readwrite("min_points", &PipelineOptions::min_points)
      .def_readwrite("support_completion", &PipelineOptions::support_completion)
      .def_readwrite("table", &PipelineOptions::table, "a known table Plane instead of detecting one, or None")
      .def_readwrite("workspace", &PipelineOptions::workspace)
      .def_readwrite("clearance_m", &PipelineOptions::clearance_m, "the constraint set's margin")
      .def_readwrite("threads", &PipelineOptions::threads, "0: one per core")
      .def("check", [](const PipelineOptions& o) {
        std::vector<std::string> out;
        for (const auto& e : checkPipelineOptions(o)) out.push_back(e.str());
        return out;
      }, "every option out of its range, one line each ([] when valid)");

  py::class_<PySceneResult>(m, "SceneResult", "What the scene pipeline made.")
      .def_property_readonly("constraints", [](const PySceneResult& r) { return r.result.constraints; })
      .def_property_readonly("objects", [](const PySceneResult& r) {
        py::list out;
        for (const auto& f : r.result.fits) out.append(fitDict(f, r.scene->role(f.id)));
        return out;
      }, "one dict per box written: id, name, method, centre, size, rotation, points, views, depth shares, ...")
      .def_property_readonly("clouds", [](const PySceneResult& r) {
        py::dict out;
        for (const auto& c : r.result.clouds) out[py::int_(c.id)] = pointsArray(c.points_base);
        return out;
      }, "{id: (N, 3) cleaned points in the base frame} for every object with points")
      .def_property_readonly("table", [](const PySceneResult& r) { return r.result.table; })
      .def_property_readonly("table_inliers", [](const PySceneResult& r) { return r.result.table_inliers; })
      .def_property_readonly("warnings", [](const PySceneResult& r) { return r.result.warnings; })
      .def_property_readonly("camera_names", [](const PySceneResult& r) { return r.result.camera_names; })
      .def_property_readonly("times_ms", [](const PySceneResult& r) {
        const auto& t = r.result.times;
        py::dict d;
        d["lift"] = t.lift_ms;
        d["consistency"] = t.consistency_ms;
        d["fuse"] = t.fuse_ms;
        d["clean"] = t.clean_ms;
        d["plane"] = t.plane_ms;
        d["boxes"] = t.boxes_ms;
        d["hull"] = t.hull_ms;
        d["silhouette"] = t.silhouette_ms;
        return d;
      })
      .def("summary", [](const PySceneResult& r) { return summaryTable(r.result); }, "the table `tangent scene` prints")
      .def("write_report", [](const PySceneResult& r, const std::string& dir) {
             auto files = take(writeReport(dir, *r.scene, *r.views, r.result));
             py::dict d;
             d["overlays"] = files.overlays;
             d["cloud_ply"] = files.cloud_ply;
             d["summary"] = files.summary;
             return d;
           }, py::arg("dir"), "overlays (PNG), scene.ply and summary.txt, as `tangent scene --report`");

  m.def(
      "run_scene",
      [](const std::string& path, const std::optional<PipelineOptions>& options, const std::vector<int>& bop_images) {
        namespace fs = std::filesystem;
        auto scene = std::make_shared<SceneDescription>();
        const bool bop = fs::is_directory(path) && fs::exists(fs::path(path) / "scene_camera.json");
        if (bop) {
          if (bop_images.empty()) raise(path + ": a BOP scene needs bop_images (the image ids to fuse)");
          *scene = take(readBopScene(path, bop_images));
        } else {
          *scene = take(readSceneDescription(path));
        }
        PipelineOptions o = optionsOr(options);
        if (o.source_scene.empty()) o.source_scene = path;
        auto views = std::make_shared<std::vector<View>>(take(loadViews(*scene)));
        return run(std::move(scene), std::move(views), o);
      },
      py::arg("path"), py::arg("options") = py::none(), py::arg("bop_images") = std::vector<int>{},
      "`tangent scene` on a scene folder (or its scene.yaml, or a BOP scene with bop_images): every view "
      "loaded and fused into a constraint set.");

  m.def(
      "run_pipeline",
      [](const std::vector<calib::CameraModel>& cameras, const py::sequence& depths, const py::sequence& masks,
         const std::vector<SceneObject>& objects, const std::optional<PipelineOptions>& options, double depth_scale_m) {
        if (cameras.empty()) raise("run_pipeline: no cameras");
        if (py::len(depths) != cameras.size() || py::len(masks) != cameras.size())
          raise("run_pipeline: " + std::to_string(cameras.size()) + " cameras need as many depth images and masks, got " +
                std::to_string(py::len(depths)) + " and " + std::to_string(py::len(masks)));
        auto scene = std::make_shared<SceneDescription>();
        auto views = std::make_shared<std::vector<View>>();
        scene->frames = {"0"};
        scene->objects = objects;
        for (std::size_t i = 0; i < cameras.size(); ++i) {
          const calib::CameraModel& c = cameras[i];
          if (auto why = c.check(); !why.empty()) raise("cameras[" + std::to_string(i) + "] " + c.name + ": " + why);
          SceneCamera sc;
          sc.model = c;
          if (sc.model.name.empty()) sc.model.name = "camera" + std::to_string(i);
          scene->cameras.push_back(sc);
          View v;
          v.camera_index = i;
          v.frame = "0";
          v.depth = depthArg(depths[i], "depths[" + std::to_string(i) + "]", c.width, c.height, depth_scale_m);
          v.mask = maskArg(masks[i], "masks[" + std::to_string(i) + "]", c.width, c.height);
          views->push_back(std::move(v));
        }
        PipelineOptions o = optionsOr(options);
        if (o.source_scene.empty()) o.source_scene = "python";
        return run(std::move(scene), std::move(views), o);
      },
      py::arg("cameras"), py::arg("depths"), py::arg("masks"), py::arg("objects") = std::vector<SceneObject>{},
      py::arg("options") = py::none(), py::arg("depth_scale_m") = 0.001,
      "The scene pipeline on your own images: per camera a Camera (K, distortion, T_base_camera), an (H, W) "
      "depth image (float32/float64 metres, or uint16 units of depth_scale_m; 0/NaN = no measurement) and an "
      "(H, W) instance id mask (0 = background; ids as in `objects`, others are obstacles).");

  py::class_<calib::HandEyeResult>(m, "HandEyeResult")
      .def_property_readonly("method", [](const calib::HandEyeResult& r) { return std::string(toString(r.method)); })
      .def_property_readonly("X", [](const calib::HandEyeResult& r) { return toArray(r.X); },
                             "T_gripper_camera (eye-in-hand) or T_base_camera (eye-to-hand)")
      .def_property_readonly("Y", [](const calib::HandEyeResult& r) { return toArray(r.Y); },
                             "T_base_board (eye-in-hand) or T_gripper_board (eye-to-hand)")
      .def_readonly("rms_rotation_deg", &calib::HandEyeResult::rms_rotation_deg)
      .def_readonly("max_rotation_deg", &calib::HandEyeResult::max_rotation_deg)
      .def_readonly("rms_translation_mm", &calib::HandEyeResult::rms_translation_mm)
      .def_readonly("max_translation_mm", &calib::HandEyeResult::max_translation_mm)
      .def_readonly("rotation_deg", &calib::HandEyeResult::rotation_deg, "per view: its board pose's distance from Y")
      .def_readonly("translation_mm", &calib::HandEyeResult::translation_mm);

  m.def(
      "solve_hand_eye",
      [](const py::object& T_base_gripper, const py::object& T_camera_board, const std::string& setup,
         const std::string& method) {
        calib::HandEyeSetup s;
        if (setup == "eye_in_hand") {
          s = calib::HandEyeSetup::kEyeInHand;
        } else if (setup == "eye_to_hand") {
          s = calib::HandEyeSetup::kEyeToHand;
        } else {
          throw py::value_error("setup: 'eye_in_hand' or 'eye_to_hand', not '" + setup + "'");
        }
        calib::HandEyeMethod mth;
        if (!calib::parseHandEyeMethod(method, &mth))
          throw py::value_error("method: tsai, park, horaud, andreff, daniilidis, shah or li, not '" + method + "'");
        const auto A = posesArg(T_base_gripper, "T_base_gripper");
        const auto B = posesArg(T_camera_board, "T_camera_board");
        if (A.size() != B.size())
          throw py::value_error("T_base_gripper and T_camera_board: " + std::to_string(A.size()) + " and " +
                                std::to_string(B.size()) + " poses; they must pair up");
        if (auto why = calib::checkHandEyeMotion(A, s); !why.empty()) raise(why);
        return take(calib::solveHandEye(s, A, B, mth));
      },
      py::arg("T_base_gripper"), py::arg("T_camera_board"), py::arg("setup") = "eye_in_hand", py::arg("method") = "park",
      "Hand-eye calibration from paired robot poses and board poses seen by the camera ((N, 4, 4) each, N >= 3), "
      "as `tangent calib handeye`.");
}

}  // namespace tangent::python
