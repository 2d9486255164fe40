#include "mujoco_util.hpp"

#include <fstream>

namespace tangent::eval {

std::mutex& mujocoXmlMutex() {
  static std::mutex m;
  return m;
}

Result<ModelPtr> loadModel(const std::string& path) {
  if (!std::ifstream(path)) return Diagnostics{{path, 0, 0, "", "cannot read the MuJoCo model"}};
  char error[1024] = {};
  std::lock_guard<std::mutex> lock(mujocoXmlMutex());
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!m) return Diagnostics{{path, 0, 0, "", std::string("MuJoCo cannot load it: ") + error}};
  return ModelPtr(m);
}

namespace {
int lookup(const mjModel* m, int type, const char* what, const std::string& name, const std::string& path,
           Diagnostics* missing) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0 && missing) missing->push_back({path, 0, 0, "", std::string("no ") + what + " named " + name});
  return id;
}
}  // namespace

int jointId(const mjModel* m, const std::string& name, const std::string& path, Diagnostics* missing) {
  return lookup(m, mjOBJ_JOINT, "joint", name, path, missing);
}
int bodyId(const mjModel* m, const std::string& name, const std::string& path, Diagnostics* missing) {
  return lookup(m, mjOBJ_BODY, "body", name, path, missing);
}
int geomId(const mjModel* m, const std::string& name, const std::string& path, Diagnostics* missing) {
  return lookup(m, mjOBJ_GEOM, "geom", name, path, missing);
}
int actuatorId(const mjModel* m, const std::string& name, const std::string& path, Diagnostics* missing) {
  return lookup(m, mjOBJ_ACTUATOR, "actuator", name, path, missing);
}

}  // namespace tangent::eval
