#include "batch_insert.hpp"

#include <bit>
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
  // Fewer rows than a full statement go in as statements of powers of two
  // rows: a group of generations leaves a remainder of any size, and each
  // size would be another statement to prepare (costly for wide rows).
  std::size_t index = 0;
  for (int left = rows; left > 0;) {
    const int size =
        left == rows_per_statement_ ? left : std::bit_floor(static_cast<unsigned>(left));
    Statement& insert = statement_for(size);
    for (int parameter = 1; parameter <= size * columns_; ++parameter, ++index) {
      std::visit([&](const auto& v) { insert.bind(parameter, v); }, values_[index]);
    }
    insert.run_keeping_bindings();  // every parameter is bound again before the next run
    left -= size;
  }
  values_.clear();
}

}  // namespace deburr
