// Filter (the ATACOM filter, built as `tangent filter replay` builds it), FilterStep, PolicyRunner and
// CartesianPolicy. step() checks its arrays, then calls the C++ step on them in place.
#include <memory>
#include <optional>

#include "common.hpp"
#include "filter_cmd.hpp"
#include "py_robot.hpp"
#include "tangent/constraints/cartesian_policy.hpp"
#include "tangent/constraints/policy_runner.hpp"
#include "tangent/constraints/snapshot.hpp"

namespace tangent::python {

using namespace tangent::constraints;

namespace {

struct PyFilter {
  tools::FilterSetup setup;
  std::unique_ptr<RowSet> probe;  // a copy of the rows for evaluate(): the filter's own stay untouched
  ConstraintSnapshot snapshot;     // set_snapshot()'s buffer

  AtacomFilter& filter() { return *setup.filter; }
  const AtacomFilter& filter() const { return *setup.filter; }
};

PyFilter makeFilter(const py::object& robot, const py::object& constraints, const std::string& config, double rate_hz,
                    int live_boxes) {
  if (!(rate_hz >= 0) || !std::isfinite(rate_hz)) throw py::value_error("rate_hz: must be finite and >= 0 (0: the config's)");
  if (live_boxes < 0) throw py::value_error("live_boxes: must be >= 0");
  ConstraintSet scene;
  if (py::isinstance<py::str>(constraints)) {
    scene = take(readConstraintSet(constraints.cast<std::string>()));
  } else {
    scene = constraints.cast<ConstraintSet>();
  }
  PyFilter out;
  if (py::isinstance<py::str>(robot)) {
    out.setup = take(tools::setupFilter(robot.cast<std::string>(), config, scene, rate_hz, live_boxes));
  } else {
    const auto& r = robot.cast<const PyRobot&>();
    if (!r.spheres) raise("robot " + r.model->name() + " has no sphere cover (pass spheres= to RobotModel or set .spheres)");
    tools::LoadedRobot loaded{*r.model, r.spheres};
    out.setup = take(tools::setupFilter(std::move(loaded), r.scene_links, config, scene, rate_hz, live_boxes));
  }
  out.probe = std::make_unique<RowSet>(out.filter().rowSet());
  out.snapshot = ConstraintSnapshot(out.filter().rowSet().liveCapacity());
  return out;
}

std::vector<std::string> staleReasons(int bits) {
  std::vector<std::string> out;
  if (bits & kStaleAction) out.emplace_back("action");
  if (bits & kStaleState) out.emplace_back("state");
  if (bits & kStalePerception) out.emplace_back("perception");
  if (bits & kPerceptionIncomplete) out.emplace_back("perception incomplete");
  return out;
}

double timeArg(const py::object& t, const char* name) {
  const double v = t.cast<double>();
  if (!std::isfinite(v)) throw py::value_error(std::string(name) + ": must be finite");
  return v;
}

}  // namespace

void bindFilter(py::module_& m) {
  py::enum_<FilterStatus>(m, "FilterStatus", "What the filter did at a step.")
      .value("ok", FilterStatus::kOk, "the action passed (projected onto the tangent space) unscaled")
      .value("scaled", FilterStatus::kScaled, "shortened by the velocity limits or the discrete-time guard")
      .value("infeasible", FilterStatus::kInfeasible, "the touching rows could not all be kept")
      .value("invalid", FilterStatus::kInvalid, "an input held NaN/Inf or had the wrong size: zero velocity")
      .value("stale", FilterStatus::kStale, "an input was too old (or dated in the future): braking");

  py::class_<FilterStep>(m, "FilterStep", "The status of one filter step (everything the C++ FilterStep has).")
      .def_readonly("status", &FilterStep::status)
      .def_readonly("stale_inputs", &FilterStep::stale_inputs, "bits: 1 action, 2 state, 4 perception, 8 perception incomplete")
      .def_property_readonly("stale_reasons", [](const FilterStep& s) { return staleReasons(s.stale_inputs); })
      .def_readonly("k_max", &FilterStep::k_max, "largest constraint value (<= 0: safe)")
      .def_readonly("k_max_row", &FilterStep::k_max_row, "its row (Filter.describe(row) names it)")
      .def_readonly("touching", &FilterStep::touching, "rows with k > -tau")
      .def_property_readonly("touching_rows", [](const FilterStep& s) {
        return std::vector<int>(s.touching_rows.row, s.touching_rows.row + s.touching_rows.count);
      }, "up to 16 touching rows, the largest k first")
      .def_property_readonly("touching_k", [](const FilterStep& s) {
        return std::vector<double>(s.touching_rows.k, s.touching_rows.k + s.touching_rows.count);
      }, "their constraint values")
      .def_readonly("scale", &FilterStep::scale)
      .def_readonly("saturation_scale", &FilterStep::saturation_scale)
      .def_readonly("guard_scale", &FilterStep::guard_scale)
      .def_readonly("bq_sigma_max", &FilterStep::bq_sigma_max)
      .def_readonly("touching_sigma_min", &FilterStep::touching_sigma_min)
      .def_readonly("over_constrained", &FilterStep::over_constrained)
      .def_readonly("perception_age_s", &FilterStep::perception_age_s)
      .def_readonly("perception_inflation_m", &FilterStep::perception_inflation_m)
      .def("__repr__", [](const FilterStep& s) {
        return std::string("<FilterStep ") + toString(s.status) + " k_max " + std::to_string(s.k_max) + " touching " +
               std::to_string(s.touching) + " scale " + std::to_string(s.scale) + ">";
      });

  py::class_<PyFilter>(m, "Filter",
                       "The ATACOM safety filter for a robot and a constraint set, built as `tangent filter replay` "
                       "builds it. step() allocates nothing in C++ and never returns NaN.")
      .def(py::init(&makeFilter), py::arg("robot"), py::arg("constraints"), py::arg("config") = "",
           py::arg("rate_hz") = 0.0, py::arg("live_boxes") = 0,
           "robot: a robot config path (with a sphere cover) or a RobotModel; constraints: a path or a "
           "ConstraintSet; config: a filter config (tangent/filter YAML, e.g. data/filters/pick_fr3.yaml; '' = "
           "built-in defaults); rate_hz: the control rate (0: the config's); live_boxes: slots for set_snapshot().")
      .def_property_readonly("dof", [](const PyFilter& f) { return f.filter().dof(); })
      .def_property_readonly("rows", [](const PyFilter& f) { return f.filter().rows(); })
      .def_property_readonly("dt_s", [](const PyFilter& f) { return f.filter().config().dt_s; })
      .def_property_readonly("rate_hz", [](const PyFilter& f) { return 1 / f.filter().config().dt_s; })
      .def_property_readonly("v_max", [](const PyFilter& f) { return f.filter().config().v_max; },
                             "G = diag(v_max) (rad/s)")
      .def_property_readonly("a_max", [](const PyFilter& f) { return f.filter().config().a_max; },
                             "braking deceleration (rad/s^2)")
      .def_property_readonly("stale_after_s", [](const PyFilter& f) { return f.filter().config().stale_after_s; })
      .def_property_readonly("robot", [](const PyFilter& f) {
        PyRobot r;
        r.model = std::make_shared<RobotModel>(f.setup.robot.model);
        r.spheres = f.setup.robot.spheres;
        r.kin = std::make_shared<Kinematics>(*r.model);
        return r;
      }, "a copy of the robot model the filter uses")
      .def("describe", [](const PyFilter& f, int row) {
             if (row < 0 || row >= f.filter().rows()) throw py::index_error("row " + std::to_string(row) + " out of range");
             return f.filter().rowSet().describe(row);
           }, py::arg("row"), "one line naming the row: 'box crate: fr3_link5 sphere 3'")
      .def_property_readonly("row_names", [](const PyFilter& f) {
        std::vector<std::string> out;
        for (int i = 0; i < f.filter().rows(); ++i) out.push_back(f.filter().rowSet().describe(i));
        return out;
      })
      .def_property_readonly("row_types", [](const PyFilter& f) {
        std::vector<std::string> out;
        for (const auto& info : f.filter().rowSet().info()) out.emplace_back(toString(info.type));
        return out;
      }, "'joint_limit', 'workspace', 'plane', 'box', 'self_collision' or 'link_point' per row")
      .def(
          "step",
          [](PyFilter& f, const py::object& q, const py::object& dq_policy, const py::object& now,
             const py::object& action_time, const py::object& state_time, const py::object& out) {
            const Eigen::Index n = f.filter().dof();
            VectorArg qa(q, "q", n);
            VectorArg da(dq_policy, "dq_policy", n);
            auto result = outputVector(out, "out", n);
            Eigen::Map<Eigen::VectorXd> dq_safe(result.mutable_data(), n);
            FilterStep s;
            if (now.is_none()) {
              if (!action_time.is_none() || !state_time.is_none())
                throw py::value_error("action_time and state_time need now");
              s = f.filter().step(qa.map(), da.map(), dq_safe);
            } else {
              StepTimes t;
              t.now_s = timeArg(now, "now");
              t.action_time_s = action_time.is_none() ? t.now_s : timeArg(action_time, "action_time");
              t.state_time_s = state_time.is_none() ? t.now_s : timeArg(state_time, "state_time");
              s = f.filter().step(qa.map(), da.map(), t, dq_safe);
            }
            return py::make_tuple(std::move(result), s);
          },
          py::arg("q"), py::arg("dq_policy"), py::arg("now") = py::none(), py::arg("action_time") = py::none(),
          py::arg("state_time") = py::none(), py::arg("out") = py::none(),
          "One control step: q (rad) measured at state_time, the policy's joint velocity dq_policy (rad/s) "
          "issued at action_time, the tick `now` (seconds on your clock; without times both inputs count as "
          "fresh; action_time/state_time default to now). Returns (dq_safe, FilterStep); out= writes dq_safe "
          "into an array of yours instead of a new one.")
      .def("reject", [](PyFilter& f, const py::object& out) {
             auto result = outputVector(out, "out", f.filter().dof());
             Eigen::Map<Eigen::VectorXd> dq(result.mutable_data(), f.filter().dof());
             const FilterStep s = f.filter().reject(dq);
             return py::make_tuple(std::move(result), s);
           }, py::arg("out") = py::none(),
           "An upstream stage found invalid input: zero velocity, status invalid, the brake ramp restarts.")
      .def("evaluate", [](PyFilter& f, const py::object& q) {
             const int n = f.filter().dof(), rows = f.filter().rows();
             VectorArg qa(q, "q", n);
             Eigen::VectorXd k(rows), psi(rows);
             Eigen::MatrixXd J(rows, n);
             f.probe->evaluate(qa.map(), k, J, psi);
             return py::make_tuple(k, J, psi);
           }, py::arg("q"), "(k (rows,), J_k (rows x dof), psi (rows,)) of every row at q; k <= 0 is safe")
      .def_property_readonly("k", [](const PyFilter& f) { return f.filter().k(); }, "constraint values of the last step")
      .def_property_readonly("unscaled_velocity", [](const PyFilter& f) { return f.filter().unscaledVelocity(); })
      .def_property_readonly("all_touching_rows", [](const PyFilter& f) { return f.filter().touchingRows(); },
                             "every touching row of the last step, in row order")
      .def_property_readonly("live_capacity", [](const PyFilter& f) { return f.filter().rowSet().liveCapacity(); })
      .def(
          "set_snapshot",
          [](PyFilter& f, double capture_time_s, const std::vector<Box>& boxes, int untracked, long long sequence) {
            const int capacity = f.filter().rowSet().liveCapacity();
            if (capacity == 0) raise("set_snapshot: the filter has no live box slots (Filter(..., live_boxes=N))");
            if (static_cast<int>(boxes.size()) > capacity)
              raise("set_snapshot: " + std::to_string(boxes.size()) + " boxes for " + std::to_string(capacity) + " slots");
            if (!std::isfinite(capture_time_s)) throw py::value_error("capture_time_s: must be finite");
            ConstraintSnapshot& s = f.snapshot;
            s.capture_time_s = capture_time_s;
            s.sequence = sequence;
            s.untracked = untracked;
            for (int i = 0; i < capacity; ++i) {
              LiveBox& b = s.boxes[static_cast<std::size_t>(i)];
              b = LiveBox{};
              if (i >= static_cast<int>(boxes.size())) continue;
              const Box& in = boxes[static_cast<std::size_t>(i)];
              b.active = true;
              b.id = in.id;
              b.center_m = in.center_m;
              b.R_base_box = in.R_base_box;
              b.size_m = in.size_m;
              b.velocity_mps = in.velocity_mps;
              b.angular_velocity_radps = in.angular_velocity_radps;
            }
            int bad = -1;
            const SnapshotProblem p = f.filter().setSnapshot(s, &bad);
            if (p != SnapshotProblem::kOk)
              raise("set_snapshot: box " + std::to_string(bad) + ": " + toString(p) + " (the previous snapshot stays in use)");
          },
          py::arg("capture_time_s"), py::arg("boxes"), py::arg("untracked") = 0, py::arg("sequence") = 0,
          "Live mode: the boxes perception saw at capture_time_s fill the live slots (slot i = boxes[i]; "
          "the rest empty). untracked: obstacles seen without a slot (the filter brakes while > 0).")
      .def("__repr__", [](const PyFilter& f) {
        return "<Filter " + f.setup.robot.model.name() + ": " + std::to_string(f.filter().rows()) + " rows at " +
               std::to_string(1 / f.filter().config().dt_s) + " Hz>";
      });

  py::class_<CartesianPolicy>(m, "CartesianPolicy",
                              "A Cartesian-velocity policy (e.g. end-effector x-y, m/s) mapped to joint velocities by "
                              "damped least squares at the current q.")
      .def(py::init([](const PyRobot& robot, const std::string& link, const py::object& point_link_m,
                       std::array<bool, 3> axes, double damping_m) {
             CartesianPolicyConfig c;
             c.link = link;
             c.point_link_m = vector3Arg(point_link_m, "point_link_m");
             c.axes = axes;
             c.damping_m = damping_m;
             return CartesianPolicy(*robot.model, c);
           }),
           py::arg("robot"), py::arg("link") = "", py::arg("point_link_m") = Eigen::Vector3d::Zero().eval(),
           py::arg("axes") = std::array<bool, 3>{true, true, false}, py::arg("damping_m") = 1e-2,
           "link: '' = the tip link; axes: which base axes (x, y, z) are commanded")
      .def_property_readonly("dof", &CartesianPolicy::dof)
      .def_property_readonly("dim", &CartesianPolicy::dim, "commanded axes: the length of v")
      .def("map", [](CartesianPolicy& c, const py::object& q, const py::object& v) {
             VectorArg qa(q, "q", c.dof());
             VectorArg va(v, "v", c.dim());
             Eigen::VectorXd dq(c.dof());
             c.map(qa.map(), va.map(), dq);
             return dq;
           }, py::arg("q"), py::arg("v"), "joint velocity (rad/s) for the Cartesian velocity v (m/s) at q")
      .def("position", [](CartesianPolicy& c, const py::object& q) {
             VectorArg qa(q, "q", c.dof());
             return c.position(qa.map());
           }, py::arg("q"), "the commanded axes of the point at q (m)")
      .def_property_readonly("jacobian", [](const CartesianPolicy& c) { return Eigen::MatrixXd(c.jacobian()); },
                             "J (dim x dof) of the last map()");

  py::enum_<SubmitResult>(m, "SubmitResult")
      .value("accepted", SubmitResult::kAccepted)
      .value("wrong_size", SubmitResult::kWrongSize)
      .value("out_of_order", SubmitResult::kOutOfOrder);

  py::class_<RunnerStep>(m, "RunnerStep", "One control step of a PolicyRunner.")
      .def_readonly("filter", &RunnerStep::filter, "the FilterStep")
      .def_readonly("chunk", &RunnerStep::chunk, "sequence number of the chunk in effect (-1: none yet)")
      .def_readonly("action", &RunnerStep::action, "index of the action in effect inside it")
      .def_readonly("window_ended", &RunnerStep::window_ended, "past the executed actions: holding the last")
      .def("__repr__", [](const RunnerStep& r) {
        return std::string("<RunnerStep chunk ") + std::to_string(r.chunk) + " action " + std::to_string(r.action) + " " +
               toString(r.filter.status) + ">";
      });

  py::class_<PolicyRunner>(m, "PolicyRunner",
                           "Action chunks at the policy rate -> filter steps at the control rate. A chunk "
                           "submitted at t holds actions due at t + i / policy_rate_hz; the first `execute` are "
                           "executed, held (zoh) or interpolated (linear).")
      .def(py::init([](PyFilter& filter, double policy_rate_hz, int chunk_size, int execute, const std::string& interpolation,
                       CartesianPolicy* cartesian) {
             PolicyRunnerConfig c;
             c.policy_rate_hz = policy_rate_hz;
             c.chunk_size = chunk_size;
             c.execute = execute;
             if (interpolation == "zoh") {
               c.interpolation = Interpolation::kZeroOrderHold;
             } else if (interpolation == "linear") {
               c.interpolation = Interpolation::kLinear;
             } else {
               throw py::value_error("interpolation: 'zoh' or 'linear', not '" + interpolation + "'");
             }
             return std::make_unique<PolicyRunner>(filter.filter(), c, cartesian);
           }),
           py::arg("filter"), py::arg("policy_rate_hz") = 15.0, py::arg("chunk_size") = 10, py::arg("execute") = 8,
           py::arg("interpolation") = "zoh", py::arg("cartesian") = nullptr, py::keep_alive<1, 2>(),
           py::keep_alive<1, 7>())
      .def_property_readonly("action_dim", &PolicyRunner::actionDim)
      .def_property_readonly("policy_rate_hz", [](const PolicyRunner& r) { return r.config().policy_rate_hz; })
      .def_property_readonly("chunk_size", [](const PolicyRunner& r) { return r.config().chunk_size; })
      .def_property_readonly("execute", [](const PolicyRunner& r) { return r.config().execute; })
      .def("submit", [](PolicyRunner& r, double t_chunk_s, const py::object& actions) {
             if (!std::isfinite(t_chunk_s)) throw py::value_error("t_chunk_s: must be finite");
             MatrixArg a(actions, "actions", -1, r.actionDim());
             if (a.rows() < 1 || a.rows() > r.config().chunk_size)
               throw py::value_error("actions: " + std::to_string(a.rows()) + " rows; a chunk holds 1 to " +
                                     std::to_string(r.config().chunk_size));
             // (count, dim) row-major is the runner's dim x count column-major: no copy
             Eigen::Map<const Eigen::MatrixXd> columns(a.map().data(), r.actionDim(), a.rows());
             return r.submit(t_chunk_s, columns);
           }, py::arg("t_chunk_s"), py::arg("actions"),
           "A chunk issued at t_chunk_s: actions (count, action_dim), one action per row, as policies return them. "
           "Returns accepted, or out_of_order for a chunk older than the current one.")
      .def("step", [](PolicyRunner& r, const py::object& q, double now_s, const py::object& state_time_s,
                      const py::object& out) {
             const Eigen::Index n = r.jointAction().size();
             VectorArg qa(q, "q", n);
             if (!std::isfinite(now_s)) throw py::value_error("now_s: must be finite");
             const double state_time = state_time_s.is_none() ? now_s : timeArg(state_time_s, "state_time_s");
             auto result = outputVector(out, "out", n);
             Eigen::Map<Eigen::VectorXd> dq(result.mutable_data(), n);
             const RunnerStep s = r.step(qa.map(), now_s, state_time, dq);
             return py::make_tuple(std::move(result), s);
           }, py::arg("q"), py::arg("now_s"), py::arg("state_time_s") = py::none(), py::arg("out") = py::none(),
           "One control step at now_s with q measured at state_time_s (default now_s): (dq_safe, RunnerStep).")
      .def_property_readonly("action", [](const PolicyRunner& r) { return r.action(); }, "the policy action of the last step")
      .def_property_readonly("joint_action", [](const PolicyRunner& r) { return r.jointAction(); },
                             "the joint velocity it asked the filter for (rad/s)");
}

}  // namespace tangent::python
