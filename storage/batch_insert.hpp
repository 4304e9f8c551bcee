// BatchInsert: many rows into one table through multi-row INSERT statements
// (prepared once per size and reused: full statements, and powers of two rows
// for what is left), which costs SQLite far less per row than one statement
// per row.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "storage/database.hpp"

namespace deburr {

class BatchInsert {
 public:
  // `target` is "table (column, ...)" with `columns` columns.
  BatchInsert(Database& db, std::string target, int columns, int rows_per_statement);

  // Appends the next value of the current row. Text must outlive flush().
  BatchInsert& add(double value);
  BatchInsert& add(std::int64_t value);
  BatchInsert& add(int value) { return add(static_cast<std::int64_t>(value)); }
  BatchInsert& add(std::string_view text);
  BatchInsert& add(std::nullopt_t);
  // A value, or NULL when there is none.
  template <class T>
  BatchInsert& add(const std::optional<T>& value) {
    return value ? add(*value) : add(std::nullopt);
  }

  // Ends the current row; runs a full statement's worth of rows.
  void end_row();

  // Runs the rows not yet inserted.
  void flush();

 private:
  using Value = std::variant<std::nullopt_t, std::int64_t, double, std::string_view>;
  Statement& statement_for(int rows);

  Database& db_;
  std::string target_;
  int columns_;
  int rows_per_statement_;
  std::vector<Value> values_;
  std::map<int, Statement> statements_;
};

}  // namespace deburr
