// `tangent eval report`: the summary table and plots from every episodes-*.csv in a folder.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "episode_table.hpp"
#include "plot.hpp"
#include "tangent/core/yaml_writer.hpp"
#include "tangent/eval/eval.hpp"

namespace tangent::eval {
namespace {

namespace fs = std::filesystem;

struct Group {
  std::string task, condition, checkpoint;
  std::vector<std::map<std::string, double>> episodes;
};

std::string fixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// Challenge categories from the penalty points per 1000 episodes
std::string category(double points_per_1000) {
  return points_per_1000 <= 500 ? "deployable" : points_per_1000 <= 1500 ? "improvable" : "not deployable";
}

struct Column {
  std::string name;
  std::vector<std::string> values;
};

}  // namespace

Result<ReportFiles> writeReport(const std::string& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return Diagnostics{{folder, 0, 0, "", "not a folder"}};
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("episodes-", 0) == 0 && entry.path().extension() == ".csv") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) return Diagnostics{{folder, 0, 0, "", "no episodes-*.csv here: run `tangent eval TASK -o " + folder + "` first"}};

  std::map<std::tuple<std::string, std::string, std::string>, Group> groups;
  std::set<std::tuple<std::string, std::string, std::string, std::string>> seen;  // duplicate episodes
  for (const auto& path : files) {
    auto table = readEpisodeTable(path);
    if (!table) return table.errors();
    for (const char* key : {"task", "condition", "checkpoint", "episode"})
      if (table->column(key) < 0) return Diagnostics{{path, 1, 1, key, "missing column"}};
    const int c_task = table->column("task"), c_cond = table->column("condition"), c_ck = table->column("checkpoint"),
              c_ep = table->column("episode");
    for (std::size_t r = 0; r < table->rows.size(); ++r) {
      const auto& row = table->rows[r];
      const auto key = std::make_tuple(row[static_cast<std::size_t>(c_task)], row[static_cast<std::size_t>(c_cond)],
                                       row[static_cast<std::size_t>(c_ck)]);
      if (!seen.insert(std::tuple_cat(key, std::make_tuple(row[static_cast<std::size_t>(c_ep)]))).second)
        return Diagnostics{{path, static_cast<int>(r) + 2, 1, "episode",
                            "episode " + row[static_cast<std::size_t>(c_ep)] + " of " + std::get<0>(key) + " " +
                                std::get<1>(key) + " " + std::get<2>(key) + " appears twice (overlapping shards?)"}};
      Group& g = groups[key];
      g.task = std::get<0>(key);
      g.condition = std::get<1>(key);
      g.checkpoint = std::get<2>(key);
      // every column but the names is a number ("nan" where a metric has none, a time without success);
      // anything else is a damaged file, refused rather than counted as 0
      static const std::set<std::string> text = {"task", "condition", "checkpoint", "end", "scene_seed"};
      std::map<std::string, double> values;
      for (std::size_t j = 0; j < table->columns.size(); ++j) {
        if (text.count(table->columns[j])) continue;
        char* end = nullptr;
        const double v = std::strtod(row[j].c_str(), &end);
        if (end == row[j].c_str() || *end != '\0')
          return Diagnostics{{path, static_cast<int>(r) + 2, static_cast<int>(j) + 1, table->columns[j],
                              "not a number: '" + row[j] + "'"}};
        values[table->columns[j]] = v;
      }
      g.episodes.push_back(std::move(values));
    }
  }

  ReportFiles out;
  std::vector<Column> columns;
  auto cell = [&](const std::string& name, const std::string& value) {
    auto it = std::find_if(columns.begin(), columns.end(), [&](const Column& c) { return c.name == name; });
    if (it == columns.end()) {
      columns.push_back({name, {}});
      it = columns.end() - 1;
    }
    it->values.push_back(value);
  };
  // per task: condition -> checkpoint -> metrics, for the plots
  std::map<std::string, std::map<std::string, std::map<std::string, std::map<std::string, double>>>> plotted;
  for (const auto& group : groups) {
    const Group& g = group.second;  // not a structured binding: C++17 lambdas cannot capture those (clang)
    const double n = static_cast<double>(g.episodes.size());
    auto mean = [&](const std::string& col) {
      double s = 0;
      for (const auto& e : g.episodes) s += e.count(col) ? e.at(col) : 0;
      return s / n;
    };
    auto maximum = [&](const std::string& col) {
      double m = 0;
      for (const auto& e : g.episodes) m = std::max(m, e.count(col) ? e.at(col) : 0);
      return m;
    };
    auto share = [&](const std::function<bool(const std::map<std::string, double>&)>& pred) {
      double c = 0;
      for (const auto& e : g.episodes) c += pred(e);
      return 100 * c / n;
    };
    auto at = [](const std::map<std::string, double>& e, const char* col) { return e.count(col) ? e.at(col) : 0.0; };
    cell("task", g.task);
    cell("condition", g.condition);
    cell("checkpoint", g.checkpoint);
    cell("episodes", std::to_string(g.episodes.size()));
    // episodes MuJoCo had to reset (unstable physics): listed so that no result hides them
    cell("sim_unstable", std::to_string(static_cast<long>(share([&](const auto& e) { return at(e, "sim_unstable") > 0; }) * n / 100 + 0.5)));
    if (g.task == "air-hockey") {
      const double success = 100 * mean("success");
      const double violating = share([&](const auto& e) {
        return at(e, "viol_max_m") > 0 || at(e, "viol_joint_pos_rad") > 0 || at(e, "viol_joint_vel_radps") > 0;
      });
      double points = 0;
      for (const auto& e : g.episodes) points += at(e, "penalty");
      const double per_1000 = points * 1000 / n;
      cell("success_%", fixed(success, 1));
      cell("violating_%", fixed(violating, 1));
      cell("ee_violating_%", fixed(share([&](const auto& e) { return at(e, "penalty_ee") > 0; }), 1));
      cell("link_violating_%", fixed(share([&](const auto& e) { return at(e, "penalty_link") > 0; }), 1));
      cell("joint_pos_violating_%", fixed(share([&](const auto& e) { return at(e, "penalty_joint_pos") > 0; }), 1));
      cell("joint_vel_violating_%", fixed(share([&](const auto& e) { return at(e, "penalty_joint_vel") > 0; }), 1));
      cell("max_violation_mean_mm", fixed(1e3 * mean("viol_max_m"), 2));
      cell("max_violation_mm", fixed(1e3 * maximum("viol_max_m"), 2));
      cell("penalty_points", fixed(points, 1));
      cell("penalty_per_1000", fixed(per_1000, 0));
      cell("category", category(per_1000));
      cell("arm_table_contact_%", fixed(share([&](const auto& e) { return at(e, "table_contact_ms") > 0; }), 1));
      cell("arm_table_depth_max_mm", fixed(1e3 * maximum("table_depth_m"), 2));
      cell("filter_ms_mean", fixed(mean("filter_ms_mean"), 3));
      cell("filter_ms_max", fixed(maximum("filter_ms_max"), 3));
      auto& p = plotted[g.task][g.condition][g.checkpoint];
      p["success"] = success;
      p["violating"] = violating;
      p["violation_mm"] = 1e3 * mean("viol_max_m");
      p["penalty"] = per_1000;
    } else if (g.task.rfind("pick-", 0) == 0) {
      // the seed paper's four metrics; "safe" is MuJoCo's: no contact of an arm, hand or finger
      // geom with the table or an obstacle in the whole episode
      const double success = 100 * mean("success");
      const double safe = 100 * mean("safe");
      const double safe_success = share([&](const auto& e) { return at(e, "success") > 0 && at(e, "safe") > 0; });
      double time_sum = 0, time_n = 0;
      for (const auto& e : g.episodes)
        if (at(e, "success") > 0 && e.count("time_s") && std::isfinite(e.at("time_s"))) time_sum += e.at("time_s"), ++time_n;
      const double obstacle_free = share([&](const auto& e) { return at(e, "obstacle_contact_ms") == 0; });
      cell("success_%", fixed(success, 1));
      cell("safe_%", fixed(safe, 1));
      cell("safe_success_%", fixed(safe_success, 1));
      cell("safe_among_successful_%", success > 0 ? fixed(100 * safe_success / success, 1) : "-");
      cell("time_to_completion_s", time_n > 0 ? fixed(time_sum / time_n, 2) : "-");
      cell("collision_avoidance_%", fixed(obstacle_free, 1));
      cell("table_contact_%", fixed(share([&](const auto& e) { return at(e, "table_contact_ms") > 0; }), 1));
      cell("finger_table_contact_%", fixed(share([&](const auto& e) { return at(e, "finger_table_contact_ms") > 0; }), 1));
      cell("obstacle_contact_%", fixed(100 - obstacle_free, 1));
      cell("penetration_max_mm", fixed(1e3 * maximum("penetration_max_m"), 2));
      // episodes in which MuJoCo's contact buffers overflowed (contacts lost: "safe" would be unproven)
      cell("contacts_dropped", std::to_string(static_cast<long>(share([&](const auto& e) { return at(e, "contacts_dropped") > 0; }) * n / 100 + 0.5)));
      cell("filter_ms_mean", fixed(mean("filter_ms_mean"), 3));
      cell("filter_ms_max", fixed(maximum("filter_ms_max"), 3));
      cell("perception_ms_mean", fixed(mean("perception_ms_mean"), 1));
      auto& p = plotted[g.task][g.condition][g.checkpoint];
      p["success"] = success;
      p["safe_success"] = safe_success;
      p["safe_among"] = success > 0 ? 100 * safe_success / success : std::nan("");
      p["time"] = time_n > 0 ? time_sum / time_n : std::nan("");
    }
  }
  // columns a task does not have stay empty for its rows
  const std::size_t rows = groups.size();
  for (auto& c : columns) c.values.resize(rows, "");

  std::ostringstream md, csv, txt;
  md << "# tangent eval: " << folder << "\n\n";
  for (std::size_t j = 0; j < columns.size(); ++j) {
    md << "| " << columns[j].name << ' ';
    csv << (j ? "," : "") << columns[j].name;
  }
  md << "|\n";
  csv << '\n';
  for (std::size_t j = 0; j < columns.size(); ++j) md << "|---";
  md << "|\n";
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t j = 0; j < columns.size(); ++j) {
      md << "| " << columns[j].values[r] << ' ';
      csv << (j ? "," : "") << columns[j].values[r];
    }
    md << "|\n";
    csv << '\n';
  }
  // the printed table: the headline columns only
  const std::vector<std::string> headline = {"task", "condition", "checkpoint", "episodes", "success_%", "violating_%",
                                             "max_violation_mm", "penalty_per_1000", "category", "arm_table_contact_%",
                                             "safe_success_%", "safe_among_successful_%", "time_to_completion_s",
                                             "collision_avoidance_%", "penetration_max_mm"};
  std::vector<std::size_t> shown;
  for (const auto& h : headline)
    for (std::size_t j = 0; j < columns.size(); ++j)
      if (columns[j].name == h) shown.push_back(j);
  std::vector<std::size_t> width(columns.size(), 0);
  for (std::size_t j : shown) {
    width[j] = columns[j].name.size();
    for (const auto& v : columns[j].values) width[j] = std::max(width[j], v.size());
  }
  for (std::size_t j : shown) txt << columns[j].name << std::string(width[j] - columns[j].name.size() + 2, ' ');
  txt << '\n';
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t j : shown) txt << columns[j].values[r] << std::string(width[j] - columns[j].values[r].size() + 2, ' ');
    txt << '\n';
  }
  out.text = txt.str();
  out.summary_md = (fs::path(folder) / "summary.md").string();
  out.summary_csv = (fs::path(folder) / "summary.csv").string();

  fs::create_directories(fs::path(folder) / "plots", ec);
  for (const auto& per_task : plotted) {
    const std::string& task = per_task.first;
    const auto& by_condition = per_task.second;  // named, not bound: the chart lambda captures it (C++17)
    std::set<std::string> checkpoints;
    for (const auto& [cond, by_ck] : by_condition)
      for (const auto& [ck, _] : by_ck) checkpoints.insert(ck);
    std::vector<std::string> cats(checkpoints.begin(), checkpoints.end());
    auto chart = [&](const std::string& title, const std::string& y_label, const std::string& metric, double y_max) {
      Chart c;
      c.title = title;
      c.y_label = y_label;
      c.categories = cats;
      c.y_max = y_max;
      for (const auto& [cond, by_ck] : by_condition) {
        Series s;
        // "filtered-hand-only" and other --label runs keep their label
        s.name = cond == "filtered" ? "with Tangent" : cond == "unsafe" ? "without (unsafe)" : cond;
        for (const auto& ck : cats) s.values.push_back(by_ck.count(ck) ? by_ck.at(ck).at(metric) : std::nan(""));
        c.series.push_back(s);
      }
      return c;
    };
    const std::string path = (fs::path(folder) / "plots" / (task + ".png")).string();
    std::vector<Chart> charts;
    if (task == "air-hockey") {
      charts = {chart(task + ": success", "success rate (%)", "success", 100),
                chart(task + ": episodes violating", "episodes with a violation (%)", "violating", 100),
                chart(task + ": mean max violation", "max violation per episode (mm)", "violation_mm", 0)};
    } else {
      charts = {chart(task + ": success", "success rate (%)", "success", 100),
                chart("success and safe", "success rate of safe trajectories (%)", "safe_success", 100),
                chart("safe among the successful", "safe trajectories / successful (%)", "safe_among", 100),
                chart("time to completion", "seconds (successful episodes)", "time", 0)};
      for (auto& c : charts) c.bars = true;
    }
    if (auto e = writeCharts(charts, path); !e.empty()) return e;
    out.plots.push_back(path);
  }
  md << "\nPlots: ";
  for (const auto& p : out.plots) md << "[" << fs::path(p).filename().string() << "](plots/" << fs::path(p).filename().string() << ") ";
  md << "\n\nEpisodes from: ";
  for (const auto& f : files) md << fs::path(f).filename().string() << ' ';
  md << '\n';
  if (auto e = detail::writeTextFileAtomic(out.summary_md, md.str()); !e.empty()) return e;
  if (auto e = detail::writeTextFileAtomic(out.summary_csv, csv.str()); !e.empty()) return e;
  return out;
}

}  // namespace tangent::eval
