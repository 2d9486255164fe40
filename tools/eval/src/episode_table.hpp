#pragma once
// The episodes CSV (one row per episode, a header naming the columns) that every task writes and
// the report reads back, merging shards and conditions (tools/eval/README.md#output).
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
// Errors name the file, line and column.
Result<EpisodeTable> readEpisodeTable(const std::string& path);

}  // namespace tangent::eval
