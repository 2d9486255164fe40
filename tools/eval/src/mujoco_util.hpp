#pragma once
// Small RAII and lookup helpers over MuJoCo's C API (internal to tools/eval).
#include <mujoco/mujoco.h>

#include <memory>
#include <mutex>
#include <string>

#include "tangent/core/diagnostic.hpp"

namespace tangent::eval {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// The model in `path` (MJCF or URDF); the error names the file and MuJoCo's reason.
Result<ModelPtr> loadModel(const std::string& path);
// Held around every mj_loadXML and mj_saveLastXML of the process: MuJoCo 2.2 keeps one global
// "last parsed model", which mj_loadXML replaces and mj_saveLastXML writes out, so a load in one
// thread between another thread's load and save made that thread save the wrong model (two runs
// at once in one process: a scene file that did not parse).
std::mutex& mujocoXmlMutex();

// Ids by name; -1 with `missing` filled ("PATH: no joint NAME") when absent.
int jointId(const mjModel* m, const std::string& name, const std::string& path, Diagnostics* missing);
int bodyId(const mjModel* m, const std::string& name, const std::string& path, Diagnostics* missing);
int geomId(const mjModel* m, const std::string& name, const std::string& path, Diagnostics* missing);
int actuatorId(const mjModel* m, const std::string& name, const std::string& path, Diagnostics* missing);

}  // namespace tangent::eval
