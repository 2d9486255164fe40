// RobotModel (URDF or robot config, forward kinematics, sphere positions) and SphereCover.
#include <memory>
#include <optional>

#include "common.hpp"
#include "py_robot.hpp"
#include "robot_cmd.hpp"
#include "tangent/constraints/kinematics.hpp"
#include "tangent/constraints/robot_config.hpp"
#include "tangent/constraints/sphere_fitter.hpp"

namespace tangent::python {

using namespace tangent::constraints;

PyRobot PyRobot::load(const std::string& path, const std::map<std::string, std::string>& packages,
                      const std::string& spheres, const std::string& base_link, const std::string& tip_link) {
  PyRobot robot;
  auto loaded = take(tools::loadRobot(path, packages, spheres, base_link, tip_link));
  robot.model = std::make_shared<RobotModel>(std::move(loaded.model));
  robot.spheres = std::move(loaded.spheres);
  if (auto config = readRobotConfig(path); config.ok()) robot.scene_links = config->scene_links;
  robot.kin = std::make_shared<Kinematics>(*robot.model);
  return robot;
}

Kinematics& PyRobot::at(const py::handle& q) {
  VectorArg qa(q, "q", model->dof());
  kin->update(qa.map());
  return *kin;
}

int PyRobot::link(const std::string& name) const {
  const int index = model->linkIndex(name);
  if (index < 0) throw py::key_error("no link '" + name + "' in robot " + model->name());
  return index;
}

namespace {

py::array_t<double> rows3(const std::vector<Eigen::Vector3d>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto m = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int c = 0; c < 3; ++c) m(static_cast<py::ssize_t>(i), c) = points[i][c];
  return out;
}

py::dict statsDict(const LinkCoverStats& s) {
  py::dict d;
  d["link"] = s.link;
  d["spheres"] = s.spheres;
  d["triangles"] = s.triangles;
  d["open_edges"] = s.open_edges;
  d["coverage"] = s.coverage;
  d["max_gap_m"] = s.max_gap_m;
  d["union_volume_m3"] = s.union_volume_m3;
  d["mesh_volume_m3"] = s.mesh_volume_m3;
  d["excess_ratio"] = s.excess_ratio();
  return d;
}

SphereFitOptions fitOptions(int per_link, int total, double tolerance_m, const std::optional<std::vector<std::string>>& links,
                            const py::object& progress) {
  SphereFitOptions o;
  o.max_spheres_per_link = per_link;
  o.max_spheres_total = total;
  o.tolerance_m = tolerance_m;
  if (links) o.links = *links;
  if (!(tolerance_m > 0) || per_link < 1 || total < 1)
    throw py::value_error("fit: tolerance must be > 0 and the sphere counts at least 1");
  if (!progress.is_none())
    o.progress = [progress](int done, int count, const std::string& link) { progress(done, count, link); };
  return o;
}

}  // namespace

void bindRobot(py::module_& m) {
  py::class_<LinkSpheres>(m, "LinkSpheres", "The spheres of one link, in the link's frame.")
      .def(py::init([](std::string link, const py::object& centers, const py::object& radii) {
             MatrixArg c(centers, "centers", -1, 3);
             VectorArg r(radii, "radii", c.rows());
             LinkSpheres out{std::move(link), {}};
             for (Eigen::Index i = 0; i < c.rows(); ++i) {
               if (!(r.map()[i] > 0)) throw py::value_error("radii: entry " + std::to_string(i) + " is not > 0");
               out.spheres.push_back({c.map().row(i).transpose(), r.map()[i]});
             }
             return out;
           }),
           py::arg("link"), py::arg("centers"), py::arg("radii"))
      .def_readonly("link", &LinkSpheres::link)
      .def_property_readonly(
          "centers",
          [](const LinkSpheres& l) {
            std::vector<Eigen::Vector3d> c;
            for (const auto& s : l.spheres) c.push_back(s.center_link_m);
            return rows3(c);
          },
          "(k, 3) sphere centres in the link frame (m)")
      .def_property_readonly(
          "radii",
          [](const LinkSpheres& l) {
            py::array_t<double> r(static_cast<py::ssize_t>(l.spheres.size()));
            for (std::size_t i = 0; i < l.spheres.size(); ++i) r.mutable_at(static_cast<py::ssize_t>(i)) = l.spheres[i].radius_m;
            return r;
          },
          "(k,) radii (m)")
      .def("__len__", [](const LinkSpheres& l) { return l.spheres.size(); })
      .def("__repr__", [](const LinkSpheres& l) {
        return "<LinkSpheres " + l.link + ": " + std::to_string(l.spheres.size()) + " spheres>";
      });

  py::class_<SphereCover>(m, "SphereCover",
                          "Spheres per robot link whose union contains the link's mesh (format tangent/spheres).")
      .def(py::init([](std::string robot, double tolerance_m, std::vector<LinkSpheres> links) {
             SphereCover c;
             c.robot = std::move(robot);
             c.tolerance_m = tolerance_m;
             c.links = std::move(links);
             return c;
           }),
           py::arg("robot") = "", py::arg("tolerance_m") = 0.0, py::arg("links") = std::vector<LinkSpheres>{})
      .def_static("load", [](const std::string& path) { return take(readSphereCover(path)); }, py::arg("path"),
                  "Read a sphere cover YAML; tangent.Error names file:line:key of every problem.")
      .def_static("from_yaml",
                  [](const std::string& text, const std::string& filename) { return take(parseSphereCover(text, filename)); },
                  py::arg("text"), py::arg("filename") = "<string>")
      .def("to_yaml", &writeSphereCover)
      .def("save", [](const SphereCover& c, const std::string& path) {
             if (auto e = saveSphereCover(c, path); !e.empty()) raise(e);
           }, py::arg("path"), "Write atomically (temporary file + rename).")
      .def_static(
          "fit",
          [](const PyRobot& robot, int per_link, int total, double tolerance_m, std::optional<std::vector<std::string>> links,
             const py::object& progress) {
            auto fit = take(fitRobot(*robot.model, fitOptions(per_link, total, tolerance_m, links, progress)));
            fit.cover.stats = fit.stats;
            return fit.cover;
          },
          py::arg("robot"), py::arg("max_spheres_per_link") = 12, py::arg("max_spheres_total") = 64,
          py::arg("tolerance_m") = 0.001, py::arg("links") = py::none(), py::arg("progress") = py::none(),
          "Fit a cover to the robot's link meshes (tangent spheres fit); progress(done, total, link) is called per link.")
      .def(
          "score",
          [](const SphereCover& c, const PyRobot& robot, double tolerance_m) {
            auto stats = take(scoreCover(*robot.model, c, fitOptions(1, 1, tolerance_m, std::nullopt, py::none())));
            py::list out;
            for (const auto& s : stats) out.append(statsDict(s));
            return out;
          },
          py::arg("robot"), py::arg("tolerance_m") = 0.001,
          "Coverage and excess volume of every link of this cover against the robot's meshes.")
      .def_readwrite("robot", &SphereCover::robot)
      .def_readwrite("tolerance_m", &SphereCover::tolerance_m)
      .def_readwrite("source_urdf", &SphereCover::source_urdf)
      .def_property(
          "links", [](const SphereCover& c) { return c.links; },
          [](SphereCover& c, std::vector<LinkSpheres> links) { c.links = std::move(links); }, "list of LinkSpheres (a copy)")
      .def_property_readonly("sphere_count", &SphereCover::sphereCount)
      .def_property_readonly(
          "stats",
          [](const SphereCover& c) {
            py::list out;
            for (const auto& s : c.stats) out.append(statsDict(s));
            return out;
          },
          "per-link coverage statistics as dicts (from fit or the file's source section)")
      .def("__repr__", [](const SphereCover& c) {
        return "<SphereCover " + c.robot + ": " + std::to_string(c.links.size()) + " links, " +
               std::to_string(c.sphereCount()) + " spheres>";
      });

  py::class_<PyRobot>(m, "RobotModel",
                      "A robot: the chain from base_link to tip_link of a URDF, loaded from a robot config "
                      "(tangent/robot YAML, which also names its sphere cover) or a URDF.")
      .def(py::init([](const std::string& path, std::map<std::string, std::string> packages, const std::string& spheres,
                       const std::string& base_link, const std::string& tip_link) {
             return PyRobot::load(path, packages, spheres, base_link, tip_link);
           }),
           py::arg("path"), py::arg("packages") = std::map<std::string, std::string>{}, py::arg("spheres") = "",
           py::arg("base_link") = "", py::arg("tip_link") = "",
           "path: robot config or .urdf; packages: {name: folder} for package:// URIs; spheres: a sphere cover "
           "file instead of the config's.")
      .def_property_readonly("name", [](const PyRobot& r) { return r.model->name(); })
      .def_property_readonly("urdf_path", [](const PyRobot& r) { return r.model->urdfPath(); })
      .def_property_readonly("dof", [](const PyRobot& r) { return r.model->dof(); })
      .def_property_readonly("joint_names", [](const PyRobot& r) {
        std::vector<std::string> out;
        for (const auto& l : r.model->limits()) out.push_back(l.name);
        return out;
      })
      .def_property_readonly("lower", [](const PyRobot& r) {
        Eigen::VectorXd v(r.model->dof());
        for (int i = 0; i < r.model->dof(); ++i) v[i] = r.model->limits()[static_cast<std::size_t>(i)].lower;
        return v;
      }, "lower joint limits (rad or m)")
      .def_property_readonly("upper", [](const PyRobot& r) {
        Eigen::VectorXd v(r.model->dof());
        for (int i = 0; i < r.model->dof(); ++i) v[i] = r.model->limits()[static_cast<std::size_t>(i)].upper;
        return v;
      }, "upper joint limits (rad or m)")
      .def_property_readonly("velocity_limits", [](const PyRobot& r) {
        Eigen::VectorXd v(r.model->dof());
        for (int i = 0; i < r.model->dof(); ++i) v[i] = r.model->limits()[static_cast<std::size_t>(i)].velocity;
        return v;
      }, "joint velocity limits (rad/s or m/s)")
      .def_property_readonly("link_names", [](const PyRobot& r) {
        std::vector<std::string> out;
        for (const auto& l : r.model->links()) out.push_back(l.name);
        return out;
      })
      .def_property_readonly("base_link", [](const PyRobot& r) { return r.model->links().front().name; })
      .def_property_readonly("tip_link", [](const PyRobot& r) {
        return r.model->links()[static_cast<std::size_t>(r.model->tipLink())].name;
      })
      .def_property_readonly("warnings", [](const PyRobot& r) { return r.model->warnings(); })
      .def_property(
          "spheres", [](const PyRobot& r) { return r.spheres; },
          [](PyRobot& r, std::optional<SphereCover> cover) {
            if (cover)
              for (const auto& l : cover->links) r.link(l.link);
            r.spheres = std::move(cover);
          },
          "the sphere cover (the config's, or set one), or None")
      .def_property_readonly("scene_links", [](const PyRobot& r) { return r.scene_links; },
                             "the robot config's scene_links (links kept off the scene), or None")
      .def("check", [](const PyRobot& r, const py::object& q, double slack) {
             VectorArg qa(q, "q", -1, true);
             return r.model->checkConfiguration(qa.map(), slack);
           }, py::arg("q"), py::arg("slack") = 0.0,
           "'' when q has dof finite entries within the limits (plus slack), else why not")
      .def("fk", [](PyRobot& r, const py::object& q, const std::optional<std::string>& link) {
             const int index = link ? r.link(*link) : r.model->tipLink();
             return toArray(r.at(q).T_base_link(index));
           }, py::arg("q"), py::arg("link") = py::none(),
           "T_base_link (4x4) of `link` (default: the tip link) at joint positions q")
      .def("link_poses", [](PyRobot& r, const py::object& q) {
             Kinematics& k = r.at(q);
             py::dict out;
             for (std::size_t i = 0; i < r.model->links().size(); ++i)
               out[py::str(r.model->links()[i].name)] = toArray(k.T_base_link(static_cast<int>(i)));
             return out;
           }, py::arg("q"), "{link: T_base_link (4x4)} for every link")
      .def("point_jacobian", [](PyRobot& r, const py::object& q, const std::string& link, const py::object& point) {
             const int index = r.link(link);
             const Eigen::Vector3d p = vector3Arg(point, "point");
             Kinematics& k = r.at(q);
             Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, r.model->dof());
             k.pointJacobian(index, p, J);
             return Eigen::MatrixXd(J);
           }, py::arg("q"), py::arg("link"), py::arg("point") = Eigen::Vector3d::Zero().eval(),
           "J (3 x dof) = d p_base / dq of `point` (link frame, m) fixed on `link`")
      .def("sphere_centers", [](PyRobot& r, const py::object& q) {
             if (!r.spheres) raise("the robot has no sphere cover (pass spheres= or set .spheres)");
             Kinematics& k = r.at(q);
             std::vector<Eigen::Vector3d> centers;
             std::vector<double> radii;
             std::vector<std::string> links;
             for (const auto& l : r.spheres->links) {
               const int index = r.link(l.link);
               for (const auto& s : l.spheres) {
                 centers.push_back(k.pointInBase(index, s.center_link_m));
                 radii.push_back(s.radius_m);
                 links.push_back(l.link);
               }
             }
             return py::make_tuple(rows3(centers), py::array_t<double>(static_cast<py::ssize_t>(radii.size()), radii.data()),
                                   links);
           }, py::arg("q"), "(centers (N, 3) in the base frame, radii (N,), link names (N)) of the sphere cover at q")
      .def("__repr__", [](const PyRobot& r) {
        return "<RobotModel " + r.model->name() + ": " + std::to_string(r.model->dof()) + " joints>";
      });
}

}  // namespace tangent::python
