#include "filter_cmd.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <algorithm>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "robot_cmd.hpp"
#include "tangent/constraints/atacom_filter.hpp"
#include "tangent/constraints/cartesian_policy.hpp"
#include "tangent/constraints/constraint_set.hpp"
#include "tangent/core/yaml_writer.hpp"
#include "tangent/constraints/filter_config.hpp"
#include "tangent/constraints/policy_runner.hpp"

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

Result<FilterSetup> setupFilter(const std::string& robot_path, const std::string& config_path, const ConstraintSet& scene,
                                double rate_hz, int live_boxes) {
  auto robot = loadRobot(robot_path, {}, "");
  if (!robot) return robot.errors();
  if (!robot->spheres)
    return Diagnostics{{"", 0, 0, "", robot_path + ": the robot config names no sphere cover (spheres:)"}};
  std::optional<std::vector<std::string>> scene_links;
  // the robot config's scene_links (constraints/README.md#robot-config) unless the filter config gives them
  if (auto config = readRobotConfig(robot_path); config.ok()) scene_links = config->scene_links;
  return setupFilter(std::move(robot).value(), scene_links, config_path, scene, rate_hz, live_boxes);
}

Result<FilterSetup> setupFilter(LoadedRobot robot, const std::optional<std::vector<std::string>>& scene_links,
                                const std::string& config_path, const ConstraintSet& scene, double rate_hz,
                                int live_boxes) {
  const RobotModel& model = robot.model;
  if (!robot.spheres) return Diagnostics{{"", 0, 0, "", "the robot has no sphere cover"}};
  FilterFile file;
  if (!config_path.empty()) {
    auto f = readFilterFile(config_path);
    if (!f) return f.errors();
    file = std::move(f).value();
  }
  if (file.rows.scene_links.empty() && scene_links) file.rows.scene_links = *scene_links;
  auto row_options = rowOptions(file, model, *robot.spheres);  // reads self_collision.srdf
  if (!row_options) return row_options.errors();
  row_options->live_boxes = live_boxes;
  auto rows = RowSet::build(model, *robot.spheres, scene, *row_options);
  if (!rows) return rows.errors();
  auto created = AtacomFilter::create(std::move(rows).value(), makeConfig(file, model, rate_hz));
  if (!created) {
    // every problem, one line each, naming the config they came from and the field
    const std::string from = config_path.empty() ? std::string("filter config") : config_path;
    Diagnostics lines;
    for (const auto& e : created.errors()) lines.push_back({"", 0, 0, "", from + ": " + e.str()});
    return lines;
  }
  FilterSetup setup;
  setup.robot = std::move(robot);
  setup.filter = std::make_unique<AtacomFilter>(std::move(created).value());
  return setup;
}

Result<ActionFeed> ActionFeed::create(ActionTable actions, const ReplayOptions& o, AtacomFilter& filter,
                                     const RobotModel& model) {
  auto fail = [](const std::string& why) { return Result<ActionFeed>(Diagnostics{{"", 0, 0, "", why}}); };
  if (o.interpolate != "zoh" && o.interpolate != "linear")
    return fail("--interpolate must be zoh or linear, not '" + o.interpolate + "'");
  if (o.execute > 0 && o.chunk <= 0) return fail("--execute needs --chunk");
  if (o.chunk < 0 || o.execute < 0) return fail("--chunk and --execute must be positive");
  if (o.chunk > 0 && o.execute > o.chunk)
    return fail("--execute " + std::to_string(o.execute) + " is more than the chunk of " + std::to_string(o.chunk));
  ActionFeed feed;
  feed.actions_ = std::move(actions);
  const std::size_t n_rows = feed.actions_.t.size();
  feed.t_policy_ = feed.actions_.t;
  if (o.policy_rate_hz > 0)
    for (std::size_t i = 0; i < n_rows; ++i)
      feed.t_policy_[i] = feed.actions_.t[0] + static_cast<double>(i) / o.policy_rate_hz;
  const double dt = filter.config().dt_s;
  feed.policy_rate_ = o.policy_rate_hz > 0 ? o.policy_rate_hz
                      : n_rows > 1         ? static_cast<double>(n_rows - 1) / (feed.t_policy_.back() - feed.t_policy_.front())
                                           : 1 / dt;
  PolicyRunnerConfig runner_config;
  runner_config.policy_rate_hz = feed.policy_rate_;
  runner_config.chunk_size = o.chunk > 0 ? o.chunk : 2;
  runner_config.execute = o.chunk > 0 ? (o.execute > 0 ? o.execute : o.chunk) : 1;
  runner_config.interpolation = o.interpolate == "linear" ? Interpolation::kLinear : Interpolation::kZeroOrderHold;
  // x-y of the tip, DLS
  if (feed.actions_.cartesian) feed.cartesian_ = std::make_unique<CartesianPolicy>(model);
  feed.runner_ = std::make_unique<PolicyRunner>(filter, runner_config, feed.cartesian_.get());
  feed.stride_ = static_cast<std::size_t>(runner_config.execute);
  feed.chunk_.resize(feed.runner_->actionDim(), runner_config.chunk_size);
  feed.end_ = feed.t_policy_.back() + (o.policy_rate_hz > 0 ? 1 / o.policy_rate_hz : dt);
  return feed;
}

RunnerStep ActionFeed::step(const Eigen::VectorXd& q, double t, Eigen::VectorXd& dq) {
  const std::size_t n_rows = actions_.t.size();
  const int dim = runner_->actionDim();
  const auto chunk_size = static_cast<std::size_t>(runner_->config().chunk_size);
  // submit every chunk issued at or before t
  while (next_ < n_rows && t_policy_[next_] <= t + 1e-12) {
    const std::size_t count = std::min(chunk_size, n_rows - next_);
    for (std::size_t c = 0; c < count; ++c)
      chunk_.col(static_cast<Eigen::Index>(c)) = Eigen::Map<const Eigen::VectorXd>(actions_.a[next_ + c].data(), dim);
    runner_->submit(t_policy_[next_], chunk_.leftCols(static_cast<Eigen::Index>(count)));
    ++chunks_;
    next_ += stride_;
  }
  return runner_->step(q, t, t, dq);
}

Result<std::pair<Eigen::VectorXd, ActionFeed>> loadPolicyInput(const ReplayOptions& o, AtacomFilter& filter,
                                                                const RobotModel& model) {
  auto fail = [](const std::string& why) {
    return Result<std::pair<Eigen::VectorXd, ActionFeed>>(Diagnostics{{"", 0, 0, "", why}});
  };
  std::string why;
  const auto q0 = parseJointList(o.q0, &why);
  if (!q0) return fail(why);
  why = model.checkConfiguration(*q0);
  if (!why.empty()) return fail("--q0: " + why);
  auto actions = readActions(o.actions, model.dof());
  if (!actions) return actions.errors();
  auto feed = ActionFeed::create(std::move(actions).value(), o, filter, model);
  if (!feed) return feed.errors();
  return std::pair<Eigen::VectorXd, ActionFeed>(*q0, std::move(feed).value());
}

int replay(const ReplayOptions& o, std::ostream& out, std::ostream& err) {
  auto fail = [&](const std::string& why) {
    err << "tangent: error: " << why << '\n';
    return 1;
  };
  auto scene = readConstraintSet(o.constraints);
  if (!scene) return fail(scene.errors().front().str());
  auto setup = setupFilter(o.robot, o.config, *scene, o.rate_hz);
  if (!setup) {
    std::string lines;
    for (const auto& e : setup.errors()) lines += (lines.empty() ? "" : "\ntangent: error: ") + e.str();
    return fail(lines);
  }
  const RobotModel& model = setup->robot.model;
  const int n = model.dof();
  AtacomFilter& filter = *setup->filter;
  const FilterConfig& config = filter.config();
  auto input = loadPolicyInput(o, filter, model);
  if (!input) return fail(input.errors().front().str());
  const Eigen::VectorXd* q0 = &input->first;
  ActionFeed* feed = &input->second;
  const double dt = config.dt_s;
  const double policy_rate = feed->policyRate();
  const PolicyRunnerConfig& runner_config = feed->config();
  const double t0 = feed->start(), t_end = feed->end();
  std::ostringstream csv;
  csv.precision(9);
  csv << "t";
  for (const char* p : {"q_", "a_", "dq_"})
    for (int j = 0; j < n; ++j) csv << ',' << p << j;
  // new columns go after the original ones, so readers of the older layout keep working
  csv << ",k_max,status,scale,saturation_scale,guard_scale,touching,bq_sigma_max,touching_sigma_min\n";
  Eigen::VectorXd q = *q0, dq(n), k(filter.rows()), psi(filter.rows());
  Eigen::MatrixXd Jk(filter.rows(), n);
  RowSet probe = filter.rowSet();
  std::map<std::string, long> counts;
  std::vector<long> touching_steps(static_cast<std::size_t>(filter.rows()), 0);
  long steps = 0, violating = 0, scaled = 0;
  double max_k = -1e300;
  for (double t = t0; t < t_end - 1e-12; t = t0 + static_cast<double>(steps) * dt) {
    const RunnerStep r = feed->step(q, t, dq);
    const Eigen::VectorXd& a = feed->jointAction();
    std::string status = "ok";
    FilterStep sent = r.filter;
    if (o.unsafe) {
      dq = a;  // the same policy action, unfiltered: nothing was scaled
      sent.scale = sent.saturation_scale = sent.guard_scale = 1;
    } else {
      status = toString(r.filter.status);
      scaled += r.filter.status == FilterStatus::kScaled;
    }
    for (int row : filter.touchingRows()) ++touching_steps[static_cast<std::size_t>(row)];
    probe.evaluate(q, k, Jk, psi);
    const double km = k.maxCoeff();
    max_k = std::max(max_k, km);
    violating += km > 0;
    ++counts[status];
    csv << t;
    for (int j = 0; j < n; ++j) csv << ',' << q[j];
    for (int j = 0; j < n; ++j) csv << ',' << a[j];
    for (int j = 0; j < n; ++j) csv << ',' << dq[j];
    csv << ',' << km << ',' << status << ',' << sent.scale << ',' << sent.saturation_scale << ',' << sent.guard_scale
        << ',' << sent.touching << ',' << sent.bq_sigma_max << ',' << sent.touching_sigma_min << '\n';
    q += dt * dq;
    ++steps;
  }
  if (auto e = detail::writeTextFileAtomic(o.output, csv.str()); !e.empty()) return fail(e.front().str());
  out << (o.unsafe ? "unfiltered" : "filtered") << " replay of " << o.actions << " at " << 1 / dt << " Hz\n";
  out << "policy: " << policy_rate << " Hz, " << feed->chunks() << " chunks of " << runner_config.chunk_size << " ("
      << runner_config.execute << " executed), " << toString(runner_config.interpolation) << '\n';
  out << "steps: " << steps << "\nmax k: " << max_k << "\nviolating steps (k > 0): " << violating
      << "\nscaled steps: " << scaled << "\nstatus:";
  for (const auto& [s, c] : counts) out << ' ' << s << '=' << c;
  // the rows the filter was touching (k > -τ) most often at the visited states
  std::vector<int> order;
  for (int i = 0; i < filter.rows(); ++i)
    if (touching_steps[static_cast<std::size_t>(i)] > 0) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return touching_steps[static_cast<std::size_t>(a)] > touching_steps[static_cast<std::size_t>(b)];
  });
  out << "\ntouching rows: " << order.size() << " of " << filter.rows();
  for (std::size_t i = 0; i < std::min<std::size_t>(order.size(), 5); ++i)
    out << "\n  " << touching_steps[static_cast<std::size_t>(order[i])] << " steps  " << filter.rowSet().describe(order[i]);
  out << "\nwrote " << o.output << '\n';
  return 0;
}

// ---- the `filter` command group: replay

namespace {

void addFilterCommand(CLI::App& app) {
  auto* filter = app.add_subcommand("filter", "The ATACOM safety filter");
  filter->require_subcommand(1);
  auto* replay = filter->add_subcommand("replay", "Run the filter over a CSV of policy actions, integrating q <- q + dq dt");
  auto replay_options = std::make_shared<ReplayOptions>();
  replay->add_option("--robot", replay_options->robot, "robot config with a sphere cover")->required();
  replay->add_option("--constraints", replay_options->constraints, "constraint set YAML")->required();
  replay->add_option("--config", replay_options->config, "filter config (tangent/filter YAML); default: built-in");
  replay->add_option("--q0", replay_options->q0, "initial joint positions \"q1,...,qn\"")->required();
  replay->add_option("--actions", replay_options->actions, "CSV: t,a_0..a_{n-1} (rad/s) or t,vx,vy (m/s)")->required();
  replay->add_option("--rate", replay_options->rate_hz, "control rate (Hz); default: the config's")->check(finiteRange(1.0, 20000.0));
  replay->add_option("--policy-rate", replay_options->policy_rate_hz, "space the CSV rows at this rate instead of their t")
      ->check(finiteRange(0.1, 20000.0));
  replay->add_option("--chunk", replay_options->chunk, "actions per policy chunk (rows k*M .. k*M+N-1 issued at row k*M)")
      ->check(CLI::Range(1, 1000));
  replay->add_option("--execute", replay_options->execute, "actions of each chunk executed before the next (default: all)")
      ->check(CLI::Range(1, 1000));
  replay->add_option("--interpolate", replay_options->interpolate, "between policy actions: zoh (default) or linear")
      ->check(CLI::IsMember({"zoh", "linear"}));
  replay->add_flag("--unsafe", replay_options->unsafe, "run the same actions without the filter, for comparison");
  replay->add_option("-o,--output", replay_options->output, "output CSV")->required();
  replay->callback([replay_options] {
    const int rc = tangent::tools::replay(*replay_options, std::cout, std::cerr);
    if (rc) throw CLI::RuntimeError(rc);
  });
}

[[maybe_unused]] const bool registered = registerCommand("filter", addFilterCommand);

}  // namespace

}  // namespace tangent::tools
