// What the Python module adds to a filter step (issue #12: "at most a few µs over the C++ step").
// One process, one robot and constraint set (the FR3 pick preset, data/replay/fr3_tabletop.yaml),
// the same q and policy action:
//   FilterStep/cpp            AtacomFilter::step, as a C++ control process calls it (the baseline);
//   FilterStep/python         tangent.Filter.step(q, dq_policy) called through the interpreter
//                             (the bound method called with a prebuilt argument tuple: what the
//                             binding adds, less the bytecode of the caller's own loop);
//   FilterStep/python_times   the same with now=, action_time=, state_time= (keyword arguments);
//   FilterStep/python_out     the same with out= (no new array per step);
//   FilterStep/python_loop    `for _ in range(100): dq, s = f.step(q, dq_policy)` as Python
//                             bytecode, per step: everything a Python loop pays.
#include <benchmark/benchmark.h>
#include <pybind11/embed.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>

#include "filter_cmd.hpp"
#include "tangent/constraints/constraint_set.hpp"

namespace py = pybind11;

namespace {

const char* kRobot = TANGENT_SOURCE_DIR "/data/robots/fr3/fr3.yaml";
const char* kScene = TANGENT_SOURCE_DIR "/data/replay/fr3_tabletop.yaml";
const char* kConfig = TANGENT_SOURCE_DIR "/data/filters/pick_fr3.yaml";

// a start pose near the table with a policy action into it: the rows are touching, so the step
// does its whole work (the README's example)
const double kQ[7] = {0.0, 0.25, 0.0, -2.1, 0.0, 2.3, 0.785};
const double kDq[7] = {0.0, 0.6, 0.0, -0.5, 0.0, 0.4, 0.0};

struct Python {
  py::scoped_interpreter interpreter;
  py::object filter, step, q, dq, out;
  Python() {
    py::module_::import("sys").attr("path").attr("insert")(0, TANGENT_PYTHON_DIR);
    py::module_ tangent = py::module_::import("tangent");
    filter = tangent.attr("Filter")(kRobot, kScene, py::arg("config") = kConfig);
    step = filter.attr("step");
    py::module_ np = py::module_::import("numpy");
    q = np.attr("array")(std::vector<double>(kQ, kQ + 7));
    dq = np.attr("array")(std::vector<double>(kDq, kDq + 7));
    out = np.attr("zeros")(7);
  }
};

Python& python() {
  static Python instance;  // one interpreter for the whole run (it cannot be restarted)
  return instance;
}

void BM_CppStep(benchmark::State& state) {
  auto scene = tangent::constraints::readConstraintSet(kScene);
  auto setup = tangent::tools::setupFilter(kRobot, kConfig, *scene, 0);
  if (!setup) {
    state.SkipWithError(setup.message().c_str());
    return;
  }
  tangent::constraints::AtacomFilter& filter = *setup->filter;
  const Eigen::Map<const Eigen::VectorXd> q(kQ, 7), dq(kDq, 7);
  Eigen::VectorXd dq_safe(7);
  for (auto _ : state) {
    auto s = filter.step(q, dq, dq_safe);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(dq_safe.data());
  }
}

void BM_PythonStep(benchmark::State& state) {
  Python& p = python();
  const py::tuple args = py::make_tuple(p.q, p.dq);
  for (auto _ : state) {
    PyObject* r = PyObject_Call(p.step.ptr(), args.ptr(), nullptr);
    if (!r) throw py::error_already_set();
    Py_DECREF(r);
  }
}

void BM_PythonStepTimes(benchmark::State& state) {
  Python& p = python();
  const py::tuple args = py::make_tuple(p.q, p.dq);
  py::dict kwargs;
  kwargs["now"] = 10.0;
  kwargs["action_time"] = 10.0;
  kwargs["state_time"] = 10.0;
  for (auto _ : state) {
    PyObject* r = PyObject_Call(p.step.ptr(), args.ptr(), kwargs.ptr());
    if (!r) throw py::error_already_set();
    Py_DECREF(r);
  }
}

void BM_PythonStepOut(benchmark::State& state) {
  Python& p = python();
  const py::tuple args = py::make_tuple(p.q, p.dq);
  py::dict kwargs;
  kwargs["out"] = p.out;
  for (auto _ : state) {
    PyObject* r = PyObject_Call(p.step.ptr(), args.ptr(), kwargs.ptr());
    if (!r) throw py::error_already_set();
    Py_DECREF(r);
  }
}

void BM_PythonLoop(benchmark::State& state) {
  Python& p = python();
  py::dict scope;
  scope["f"] = p.filter;
  scope["q"] = p.q;
  scope["dq_policy"] = p.dq;
  py::exec("def run():\n    for _ in range(100):\n        dq, s = f.step(q, dq_policy)\n", scope);
  const py::object run = scope["run"];
  for (auto _ : state) run();
  state.SetItemsProcessed(state.iterations() * 100);
  state.counters["per_step"] = benchmark::Counter(static_cast<double>(state.iterations()) * 100,
                                                  benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_CppStep)->Name("FilterStep/cpp");
BENCHMARK(BM_PythonStep)->Name("FilterStep/python");
BENCHMARK(BM_PythonStepTimes)->Name("FilterStep/python_times");
BENCHMARK(BM_PythonStepOut)->Name("FilterStep/python_out");
BENCHMARK(BM_PythonLoop)->Name("FilterStep/python_loop");
BENCHMARK_MAIN();
