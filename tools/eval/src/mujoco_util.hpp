#pragma once
// Small RAII and lookup helpers over MuJoCo's C API (internal to tools/eval).
#include <mujoco/mujoco.h>

#include <memory>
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

// Ids by name; -1 with `missing` filled ("PATH: no joint NAME") when absent.
int jointId(const mjModel* m, const std::string& name, const std::string& path, Diagnostics* missing);
int bodyId(const mjModel* m, const std::string& name, const std::string& path, Diagnostics* missing);
int geomId(const mjModel* m, const std::string& name, const std::string& path, Diagnostics* missing);
int actuatorId(const mjModel* m, const std::string& name, const std::string& path, Diagnostics* missing);

}  // namespace tangent::eval
