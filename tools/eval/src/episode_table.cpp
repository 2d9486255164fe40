#include "episode_table.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tangent/core/yaml_writer.hpp"

namespace tangent::eval {

int EpisodeTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

RowBuilder& RowBuilder::add(const std::string& column, const std::string& value) {
  columns_.push_back(column);
  values_.push_back(value);
  return *this;
}
RowBuilder& RowBuilder::add(const std::string& column, double value) {
  std::ostringstream s;
  s.precision(9);
  s << value;
  return add(column, s.str());
}
RowBuilder& RowBuilder::add(const std::string& column, long value) { return add(column, std::to_string(value)); }

std::string toCsv(const EpisodeTable& table) {
  std::string out;
  for (std::size_t j = 0; j < table.columns.size(); ++j) out += (j ? "," : "") + table.columns[j];
  out += '\n';
  for (const auto& row : table.rows) {
    for (std::size_t j = 0; j < row.size(); ++j) out += (j ? "," : "") + row[j];
    out += '\n';
  }
  return out;
}

Result<std::string> writeRun(const std::string& output, const std::string& task, const std::string& condition, int shard,
                             int shards, const std::vector<EpisodeResult>& results, const std::string& trajectory_header) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(fs::path(output) / "trajectories", ec);
  if (ec) return Diagnostics{{output, 0, 0, "-o", "cannot create the folder: " + ec.message()}};
  EpisodeTable table;
  for (const auto& r : results) {
    if (table.columns.empty()) table.columns = r.row.columns();
    table.rows.push_back(r.row.values());
    if (r.trajectory.empty()) continue;
    const std::string path = (fs::path(output) / "trajectories" / (task + "-" + condition + "-" + r.label + ".csv")).string();
    if (auto e = detail::writeTextFileAtomic(path, trajectory_header + r.trajectory); !e.empty()) return e;
  }
  std::string file = "episodes-" + task + "-" + condition;
  if (shards > 1) file += "-shard-" + std::to_string(shard) + "-of-" + std::to_string(shards);
  const std::string path = (fs::path(output) / (file + ".csv")).string();
  if (auto e = detail::writeTextFileAtomic(path, toCsv(table)); !e.empty()) return e;
  return path;
}

std::uint64_t mixSeed(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::string episodeLabel(const std::string& group, int episode) {
  char b[32];
  std::snprintf(b, sizeof b, "-ep%05d", episode);
  return group + b;
}

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}
}  // namespace

Result<EpisodeTable> readEpisodeTable(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Diagnostics{{path, 0, 0, "", "cannot read"}};
  EpisodeTable table;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    auto cells = split(line);
    if (table.columns.empty()) {
      table.columns = std::move(cells);
      continue;
    }
    if (cells.size() != table.columns.size())
      return Diagnostics{{path, number, 1, "", "has " + std::to_string(cells.size()) + " cells, the header " +
                                                   std::to_string(table.columns.size())}};
    table.rows.push_back(std::move(cells));
  }
  if (table.columns.empty()) return Diagnostics{{path, 1, 1, "", "empty: no header line"}};
  return table;
}

}  // namespace tangent::eval
