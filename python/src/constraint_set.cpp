// ConstraintSet (format tangent/constraints): load, save, validate, and build one in Python.
#include <cmath>

#include "common.hpp"
#include "tangent/constraints/constraint_set.hpp"

namespace tangent::python {

using namespace tangent::constraints;

namespace {

// a finite number (setters refuse NaN as the readers do)
double finiteArg(double value, const char* name) {
  if (!std::isfinite(value)) throw py::value_error(std::string(name) + ": must be finite, got " + std::to_string(value));
  return value;
}

template <class C>
void vector3Property(py::class_<C>& cls, const char* name, Eigen::Vector3d C::*member, const char* doc) {
  cls.def_property(
      name, [member](const C& c) { return Eigen::Vector3d(c.*member); },
      [member, name](C& c, const py::object& v) { c.*member = vector3Arg(v, name); }, doc);
}

}  // namespace

void bindConstraintSet(py::module_& m) {
  py::class_<Workspace> workspace_class(m, "Workspace", "Every robot sphere stays inside [min_m, max_m] (base frame, axis-aligned).");
  workspace_class.def(py::init([](const py::object& min_m, const py::object& max_m) {
                  Workspace w{vector3Arg(min_m, "min_m"), vector3Arg(max_m, "max_m")};
                  if ((w.min_m.array() > w.max_m.array()).any()) throw py::value_error("Workspace: min_m must not exceed max_m");
                  return w;
                }),
                py::arg("min_m"), py::arg("max_m"));
  vector3Property(workspace_class, "min_m", &Workspace::min_m, "lower corner (m)");
  vector3Property(workspace_class, "max_m", &Workspace::max_m, "upper corner (m)");
  workspace_class.def("__repr__", [](const Workspace& w) {
    return "<Workspace " + py::repr(py::cast(w.min_m)).cast<std::string>() + " .. " +
           py::repr(py::cast(w.max_m)).cast<std::string>() + ">";
  });

  py::class_<Plane> plane_class(m, "Plane", "Every robot sphere stays on the side normal . x >= offset_m.");
  plane_class.def(py::init([](std::string name, const py::object& normal, double offset_m) {
              Plane p{std::move(name), vector3Arg(normal, "normal"), finiteArg(offset_m, "offset_m")};
              if (std::abs(p.normal.norm() - 1) > 1e-6) throw py::value_error("Plane: normal must have unit length");
              return p;
            }),
            py::arg("name"), py::arg("normal"), py::arg("offset_m"));
  plane_class.def_readwrite("name", &Plane::name);
  vector3Property(plane_class, "normal", &Plane::normal, "unit normal (base frame)");
  plane_class.def_property("offset_m", [](const Plane& p) { return p.offset_m; },
                     [](Plane& p, double v) { p.offset_m = finiteArg(v, "offset_m"); });
  plane_class.def("__repr__", [](const Plane& p) { return "<Plane " + p.name + " offset " + std::to_string(p.offset_m) + ">"; });

  py::class_<BoxSource>(m, "BoxSource", "How perception made a box.")
      .def_property_readonly("method", [](const BoxSource& s) { return std::string(toString(s.method)); },
                             "'points', 'points+silhouette' or 'hull'")
      .def_readonly("views", &BoxSource::views)
      .def_readonly("valid_depth_share", &BoxSource::valid_depth_share)
      .def_readonly("consistent_depth_share", &BoxSource::consistent_depth_share)
      .def_readonly("conservative", &BoxSource::conservative);

  py::class_<Box> box_class(m, "Box", "Every robot sphere stays outside this oriented box (base frame).");
  box_class.def(py::init([](std::string name, const py::object& center_m, const py::object& size_m, const py::object& R_base_box,
                      long long id, const py::object& velocity_mps) {
            Box b;
            b.name = std::move(name);
            b.center_m = vector3Arg(center_m, "center_m");
            b.size_m = vector3Arg(size_m, "size_m");
            if ((b.size_m.array() < 0).any()) throw py::value_error("size_m: edge lengths must be >= 0");
            if (!R_base_box.is_none()) b.R_base_box = rotationArg(R_base_box, "R_base_box");
            if (!velocity_mps.is_none()) b.velocity_mps = vector3Arg(velocity_mps, "velocity_mps");
            b.id = id;
            return b;
          }),
          py::arg("name"), py::arg("center_m"), py::arg("size_m"), py::arg("R_base_box") = py::none(), py::arg("id") = -1,
          py::arg("velocity_mps") = py::none(),
          "size_m: full edge lengths; R_base_box: columns are the box axes (default identity)");
  box_class.def_readwrite("name", &Box::name);
  box_class.def_readwrite("id", &Box::id);
  vector3Property(box_class, "center_m", &Box::center_m, "centre (m, base frame)");
  box_class.def_property("size_m", [](const Box& b) { return Eigen::Vector3d(b.size_m); },
                   [](Box& b, const py::object& v) {
                     const Eigen::Vector3d s = vector3Arg(v, "size_m");
                     if ((s.array() < 0).any()) throw py::value_error("size_m: edge lengths must be >= 0");
                     b.size_m = s;
                   }, "full edge lengths (m)");
  box_class.def_property("R_base_box", [](const Box& b) { return Eigen::Matrix3d(b.R_base_box); },
                   [](Box& b, const py::object& R) { b.R_base_box = rotationArg(R, "R_base_box"); },
                   "rotation; its columns are the box axes in the base frame");
  vector3Property(box_class, "velocity_mps", &Box::velocity_mps, "velocity of the centre (m/s)");
  vector3Property(box_class, "angular_velocity_radps", &Box::angular_velocity_radps, "angular velocity (rad/s)");
  box_class.def_readonly("points", &Box::points, "fused points the box was fitted to (perception)");
  box_class.def_readonly("views", &Box::views, "cameras that saw the object (perception)");
  box_class.def_readonly("source", &Box::source, "BoxSource, or None for a box perception did not make");
  box_class.def("__repr__", [](const Box& b) { return "<Box " + b.name + " id " + std::to_string(b.id) + ">"; });

  py::class_<ConstraintSet>(m, "ConstraintSet",
                            "What perception hands to the filter (format tangent/constraints): a workspace, planes and "
                            "boxes in the robot base frame, and the clearance kept from them. Lists are copies: "
                            "assign .boxes or use add_box().")
      .def(py::init([](double margin_m, std::optional<Workspace> workspace, std::vector<Plane> planes, std::vector<Box> boxes,
                       std::string frame) {
             ConstraintSet s;
             s.margin_m = finiteArg(margin_m, "margin_m");
             s.workspace = std::move(workspace);
             s.planes = std::move(planes);
             s.boxes = std::move(boxes);
             s.frame = std::move(frame);
             s.source_tool = "tangent python";
             return s;
           }),
           py::arg("margin_m") = 0.0, py::arg("workspace") = py::none(), py::arg("planes") = std::vector<Plane>{},
           py::arg("boxes") = std::vector<Box>{}, py::arg("frame") = "base")
      .def_static("load", [](const std::string& path) { return take(readConstraintSet(path)); }, py::arg("path"),
                  "Read a constraint set; tangent.Error lists every problem as file:line:column: key: message.")
      .def_static("from_yaml",
                  [](const std::string& text, const std::string& filename) { return take(parseConstraintSet(text, filename)); },
                  py::arg("text"), py::arg("filename") = "<string>")
      .def("to_yaml", &writeConstraintSet)
      .def("save", [](const ConstraintSet& s, const std::string& path) {
             if (auto e = saveConstraintSet(s, path); !e.empty()) raise(e);
           }, py::arg("path"), "Write atomically (temporary file + rename).")
      .def("validate", [](const ConstraintSet& s) {
             // the reader's rules, applied to what would be written: a set built in Python is
             // checked exactly as `tangent validate` checks its file
             std::vector<std::string> out;
             auto parsed = parseConstraintSet(writeConstraintSet(s), "<constraint set>");
             for (const auto& e : parsed.errors()) out.push_back(e.str());
             return out;
           }, "Every problem `tangent validate` would report for this set written to a file ([] when valid).")
      .def("add_box", [](ConstraintSet& s, Box b) { s.boxes.push_back(std::move(b)); }, py::arg("box"))
      .def("add_plane", [](ConstraintSet& s, Plane p) { s.planes.push_back(std::move(p)); }, py::arg("plane"))
      .def_readwrite("frame", &ConstraintSet::frame)
      .def_property("margin_m", [](const ConstraintSet& s) { return s.margin_m; },
                    [](ConstraintSet& s, double v) { s.margin_m = finiteArg(v, "margin_m"); },
                    "clearance (m) every robot sphere keeps from the scene constraints")
      .def_readwrite("workspace", &ConstraintSet::workspace)
      .def_readwrite("planes", &ConstraintSet::planes)
      .def_readwrite("boxes", &ConstraintSet::boxes)
      .def_readwrite("created", &ConstraintSet::created)
      .def_readwrite("source_scene", &ConstraintSet::source_scene)
      .def_readwrite("source_tool", &ConstraintSet::source_tool)
      .def("__repr__", [](const ConstraintSet& s) {
        return "<ConstraintSet " + std::to_string(s.planes.size()) + " planes, " + std::to_string(s.boxes.size()) +
               " boxes" + (s.workspace ? ", workspace" : "") + ">";
      });
}

}  // namespace tangent::python
