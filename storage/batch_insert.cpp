#include "batch_insert.hpp"

#include <stdexcept>

namespace deburr {

BatchInsert::BatchInsert(Database& db, std::string target, int columns, int rows_per_statement)
    : db_(db),
      target_(std::move(target)),
      columns_(columns),
      rows_per_statement_(rows_per_statement) {
  values_.reserve(static_cast<std::size_t>(columns) * rows_per_statement);
}

BatchInsert& BatchInsert::add(double value) {
  values_.emplace_back(value);
  return *this;
}

BatchInsert& BatchInsert::add(std::int64_t value) {
  values_.emplace_back(value);
  return *this;
}

BatchInsert& BatchInsert::add(std::string_view text) {
  values_.emplace_back(text);
  return *this;
}

BatchInsert& BatchInsert::add(std::nullopt_t) {
  values_.emplace_back(std::nullopt);
  return *this;
}

void BatchInsert::end_row() {
  if (values_.size() % columns_ != 0) throw std::logic_error("a row of the wrong width");
  if (static_cast<int>(values_.size() / columns_) == rows_per_statement_) flush();
}

Statement& BatchInsert::statement_for(int rows) {
  auto found = statements_.find(rows);
  if (found != statements_.end()) return found->second;
  std::string row = "(";
  for (int c = 0; c < columns_; ++c) row += c ? ",?" : "?";
  row += ")";
  std::string sql = "INSERT INTO " + target_ + " VALUES ";
  for (int r = 0; r < rows; ++r) sql += (r ? "," : "") + row;
  return statements_.emplace(rows, db_.prepare(sql)).first->second;
}

void BatchInsert::flush() {
  const int rows = static_cast<int>(values_.size()) / columns_;
  if (rows == 0) return;
  Statement& insert = statement_for(rows);
  int index = 1;
  for (const Value& value : values_) {
    std::visit([&](const auto& v) { insert.bind(index, v); }, value);
    ++index;
  }
  insert.run();
  values_.clear();
}

}  // namespace deburr
