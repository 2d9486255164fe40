#pragma once
// The episodes CSV (one row per episode, a header naming the columns) that every task writes and
// the report reads back, merging shards and conditions (tools/eval/README.md#output).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"

namespace tangent::eval {

struct EpisodeTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  // rows[i][j] is column j
  int column(const std::string& name) const;   // -1 when absent
};

// A row under construction: values in the order they are added; the first row fixes the columns.
class RowBuilder {
 public:
  RowBuilder& add(const std::string& column, const std::string& value);
  RowBuilder& add(const std::string& column, double value);
  RowBuilder& add(const std::string& column, long value);
  RowBuilder& add(const std::string& column, int value) { return add(column, static_cast<long>(value)); }
  RowBuilder& add(const std::string& column, bool value) { return add(column, static_cast<long>(value)); }
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::string>& values() const { return values_; }

 private:
  std::vector<std::string> columns_, values_;
};

std::string toCsv(const EpisodeTable& table);

// One run's results: a row and, for the first episodes, a per-step trajectory each.
struct EpisodeResult {
  RowBuilder row;
  std::string trajectory;  // CSV body without header; empty: none written
  std::string label;       // the trajectory file's name part: "CHECKPOINT-epNNNNN"
};
// Writes OUTPUT/episodes-TASK-CONDITION[-shard-i-of-n].csv and OUTPUT/trajectories/TASK-CONDITION-LABEL.csv
// (each with `trajectory_header`); returns the episodes CSV's path. Every task's runner ends here.
Result<std::string> writeRun(const std::string& output, const std::string& task, const std::string& condition, int shard,
                             int shards, const std::vector<EpisodeResult>& results, const std::string& trajectory_header);

// splitmix64: the episodes' seeds (scene and policy) from the run's seed, so an episode is the same
// whatever the thread count, the shard or the other episodes
std::uint64_t mixSeed(std::uint64_t x);
// "GROUP-epNNNNN": a trajectory's label
std::string episodeLabel(const std::string& group, int episode);
// Errors name the file, line and column.
Result<EpisodeTable> readEpisodeTable(const std::string& path);

}  // namespace tangent::eval
