#include "tangent/constraints/srdf.hpp"

#include <tinyxml.h>

#include <set>

#include "tangent/core/yaml_reader.hpp"

namespace tangent::constraints {

Result<Srdf> parseSrdf(const std::string& text, const std::string& filename) {
  Diagnostics errors;
  auto fail = [&](int line, const std::string& key, const std::string& message) {
    errors.push_back({filename, line, line ? 1 : 0, key, message});
  };
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  if (doc.Error()) {
    fail(doc.ErrorRow(), "", std::string("bad XML: ") + doc.ErrorDesc());
    return errors;
  }
  const TiXmlElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Value()) != "robot") {
    fail(robot ? robot->Row() : 1, "", "not an SRDF: the root element must be <robot>");
    return errors;
  }
  Srdf srdf;
  srdf.path = filename;
  if (const char* name = robot->Attribute("name")) srdf.robot = name;
  for (const TiXmlElement* e = robot->FirstChildElement("disable_collisions"); e;
       e = e->NextSiblingElement("disable_collisions")) {
    DisabledCollision d;
    d.line = e->Row();
    const char* a = e->Attribute("link1");
    const char* b = e->Attribute("link2");
    if (!a || !*a || !b || !*b) {
      fail(d.line, "disable_collisions", "needs the attributes link1 and link2");
      continue;
    }
    d.link1 = a;
    d.link2 = b;
    if (const char* reason = e->Attribute("reason")) d.reason = reason;
    srdf.disabled.push_back(std::move(d));
  }
  if (!errors.empty()) return errors;
  return srdf;
}

Result<Srdf> readSrdf(const std::string& path) { return detail::parseFile(path, parseSrdf); }

Result<std::vector<std::pair<std::string, std::string>>> selfCollisionPairs(const RobotModel& model,
                                                                            const SphereCover& cover,
                                                                            const Srdf& srdf) {
  Diagnostics errors;
  const auto& links = model.links();
  std::set<std::pair<int, int>> disabled;
  for (const auto& d : srdf.disabled) {
    const int a = model.linkIndex(d.link1), b = model.linkIndex(d.link2);
    for (const auto* name : {&d.link1, &d.link2})
      if (model.linkIndex(*name) < 0)
        errors.push_back({srdf.path, d.line, 1, "disable_collisions",
                          "link '" + *name + "' is not in the robot model '" + model.name() + "'"});
    if (a >= 0 && b >= 0) disabled.emplace(std::min(a, b), std::max(a, b));
  }
  if (!errors.empty()) return errors;
  // controlled joints on the tree path between two links: walk both up to the common ancestor,
  // counting the links whose parent joint is on the controlled chain
  auto depth = [&](int l) {
    int d = 0;
    for (; links[static_cast<std::size_t>(l)].parent >= 0; l = links[static_cast<std::size_t>(l)].parent) ++d;
    return d;
  };
  auto jointsBetween = [&](int a, int b) {
    int da = depth(a), db = depth(b), count = 0;
    auto up = [&](int& l, int& d) {
      count += links[static_cast<std::size_t>(l)].q_index >= 0;
      l = links[static_cast<std::size_t>(l)].parent;
      --d;
    };
    while (da > db) up(a, da);
    while (db > da) up(b, db);
    while (a != b) {
      up(a, da);
      up(b, db);
    }
    return count;
  };
  std::vector<int> with_spheres;
  for (std::size_t l = 0; l < links.size(); ++l) {
    const auto* ls = cover.find(links[l].name);
    if (ls && !ls->spheres.empty()) with_spheres.push_back(static_cast<int>(l));
  }
  std::vector<std::pair<std::string, std::string>> pairs;
  for (std::size_t i = 0; i < with_spheres.size(); ++i)
    for (std::size_t j = i + 1; j < with_spheres.size(); ++j) {
      const int a = with_spheres[i], b = with_spheres[j];
      if (disabled.count({a, b}) || jointsBetween(a, b) <= 1) continue;
      pairs.emplace_back(links[static_cast<std::size_t>(a)].name, links[static_cast<std::size_t>(b)].name);
    }
  return pairs;
}

}  // namespace tangent::constraints
