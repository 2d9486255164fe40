#include "filter_cmd.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "robot_cmd.hpp"
#include "tangent/constraints/atacom_filter.hpp"
#include "tangent/constraints/constraint_set.hpp"
#include "tangent/constraints/detail/yaml_writer.hpp"
#include "tangent/constraints/filter_config.hpp"

namespace tangent::tools {

using namespace tangent::constraints;

namespace {
std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) {
    while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\r')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(0, 1);
    out.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}
}  // namespace

Result<ActionTable> readActions(const std::string& path, int dof) {
  std::ifstream in(path);
  if (!in) return Diagnostics{{path, 0, 0, "", "cannot open actions file"}};
  ActionTable table;
  std::string line;
  int lineno = 0;
  std::size_t columns = 0;
  auto fail = [&](const std::string& why) { return Result<ActionTable>(Diagnostics{{path, lineno, 0, "", why}}); };
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    const auto cells = splitCsv(line);
    if (columns == 0) {
      // the header decides the kind
      if (cells.empty() || cells[0] != "t") return fail("header must start with t");
      if (cells.size() == 3 && cells[1] == "vx" && cells[2] == "vy") {
        table.cartesian = true;
      } else {
        if (static_cast<int>(cells.size()) != dof + 1)
          return fail("header has " + std::to_string(cells.size() - 1) + " action columns, the robot has " +
                      std::to_string(dof) + " joints (or use t,vx,vy)");
        for (int j = 0; j < dof; ++j)
          if (cells[static_cast<std::size_t>(j + 1)] != "a_" + std::to_string(j))
            return fail("header column " + std::to_string(j + 2) + " must be a_" + std::to_string(j));
      }
      columns = cells.size();
      continue;
    }
    if (cells.size() != columns)
      return fail("expected " + std::to_string(columns) + " columns, got " + std::to_string(cells.size()));
    std::vector<double> values;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      double v = 0;
      const std::string& s = cells[c];
      auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (s.empty() || ec != std::errc() || ptr != s.data() + s.size())
        return fail("column " + std::to_string(c + 1) + " ('" + s + "') is not a number");
      if (!std::isfinite(v)) return fail("column " + std::to_string(c + 1) + " is not finite");
      values.push_back(v);
    }
    if (!table.t.empty() && !(values[0] > table.t.back()))
      return fail("time " + cells[0] + " is not after the previous row's");
    table.t.push_back(values[0]);
    table.a.emplace_back(values.begin() + 1, values.end());
  }
  if (columns == 0) return Diagnostics{{path, 0, 0, "", "empty actions file"}};
  if (table.t.empty()) return Diagnostics{{path, lineno, 0, "", "no action rows"}};
  return table;
}

int replay(const ReplayOptions& o, std::ostream& out, std::ostream& err) {
  auto fail = [&](const std::string& why) {
    err << "tangent: error: " << why << '\n';
    return 1;
  };
  auto robot = loadRobot(o.robot, {}, "");
  if (!robot) return fail(robot.errors().front().str());
  const RobotModel& model = robot->model;
  if (!robot->spheres) return fail(o.robot + ": the robot config names no sphere cover (spheres:)");
  const int n = model.dof();
  auto scene = readConstraintSet(o.constraints);
  if (!scene) return fail(scene.errors().front().str());
  FilterFile file;
  if (!o.config.empty()) {
    auto f = readFilterFile(o.config);
    if (!f) return fail(f.errors().front().str());
    file = std::move(f).value();
  }
  if (file.rows.scene_links.empty()) {
    // the robot config's scene_links (formats.md) unless the filter config gives them
    auto config = readRobotConfig(o.robot);
    if (config.ok() && config->scene_links) file.rows.scene_links = *config->scene_links;
  }
  std::string why;
  const auto q0 = parseJointList(o.q0, &why);
  if (!q0) return fail(why);
  why = model.checkConfiguration(*q0);
  if (!why.empty()) return fail("--q0: " + why);
  auto actions = readActions(o.actions, n);
  if (!actions) return fail(actions.errors().front().str());
  auto rows = RowSet::build(model, *robot->spheres, *scene, file.rows);
  if (!rows) return fail(rows.errors().front().str());
  const FilterConfig config = makeConfig(file, model, o.rate_hz);
  AtacomFilter filter(std::move(rows).value(), config);
  Kinematics kin(model);
  Eigen::Matrix<double, 3, Eigen::Dynamic> J_ee(3, n);

  // policy times: the file's, or evenly spaced at --policy-rate
  std::vector<double> t_policy = actions->t;
  if (o.policy_rate_hz > 0)
    for (std::size_t i = 0; i < t_policy.size(); ++i) t_policy[i] = actions->t[0] + static_cast<double>(i) / o.policy_rate_hz;
  const double dt = config.dt_s;
  const double t0 = t_policy.front(), t_end = t_policy.back() + (o.policy_rate_hz > 0 ? 1 / o.policy_rate_hz : dt);
  std::ostringstream csv;
  csv.precision(9);
  csv << "t";
  for (const char* p : {"q_", "a_", "dq_"})
    for (int j = 0; j < n; ++j) csv << ',' << p << j;
  csv << ",k_max,status\n";
  Eigen::VectorXd q = *q0, a(n), dq(n), k(filter.rows()), psi(filter.rows());
  Eigen::MatrixXd Jk(filter.rows(), n);
  RowSet probe = filter.rowSet();
  std::map<std::string, long> counts;
  long steps = 0, violating = 0, scaled = 0;
  double max_k = -1e300;
  std::size_t row = 0;
  for (double t = t0; t < t_end - 1e-12; t = t0 + static_cast<double>(steps) * dt) {
    // zero-order hold: the newest policy action issued at or before t
    while (row + 1 < t_policy.size() && t_policy[row + 1] <= t + 1e-12) ++row;
    const auto& act = actions->a[row];
    if (actions->cartesian) {
      // damped least squares on the end-effector x-y rows; the height is the constraints' job
      kin.update(q);
      kin.pointJacobian(model.tipLink(), Eigen::Vector3d::Zero(), J_ee);
      const Eigen::MatrixXd Jxy = J_ee.topRows(2);
      const Eigen::Vector2d v(act[0], act[1]);
      a = Jxy.transpose() * (Jxy * Jxy.transpose() + 1e-4 * Eigen::Matrix2d::Identity()).ldlt().solve(v);
    } else {
      a = Eigen::Map<const Eigen::VectorXd>(act.data(), n);
    }
    std::string status = "ok";
    if (o.unsafe) {
      dq = a;
    } else {
      const auto r = filter.step(q, a, t, t_policy[row], t, dq);
      status = toString(r.status);
      scaled += r.status == FilterStatus::kScaled;
    }
    probe.evaluate(q, k, Jk, psi);
    const double km = k.maxCoeff();
    max_k = std::max(max_k, km);
    violating += km > 0;
    ++counts[status];
    csv << t;
    for (int j = 0; j < n; ++j) csv << ',' << q[j];
    for (int j = 0; j < n; ++j) csv << ',' << a[j];
    for (int j = 0; j < n; ++j) csv << ',' << dq[j];
    csv << ',' << km << ',' << status << '\n';
    q += dt * dq;
    ++steps;
  }
  if (auto e = detail::writeTextFileAtomic(o.output, csv.str()); !e.empty()) return fail(e.front().str());
  out << (o.unsafe ? "unfiltered" : "filtered") << " replay of " << o.actions << " at " << 1 / dt << " Hz\n";
  out << "steps: " << steps << "\nmax k: " << max_k << "\nviolating steps (k > 0): " << violating
      << "\nscaled steps: " << scaled << "\nstatus:";
  for (const auto& [s, c] : counts) out << ' ' << s << '=' << c;
  out << "\nwrote " << o.output << '\n';
  return 0;
}

}  // namespace tangent::tools
