#include "numbers.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>

namespace deburr {

std::optional<double> parse_finite(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::vector<std::string_view> split_list(std::string_view text, std::string_view separators) {
  std::vector<std::string_view> pieces;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = std::min(text.find_first_of(separators, start), text.size());
    pieces.push_back(text.substr(start, end - start));
    if (end == text.size()) return pieces;
    start = end + 1;
  }
}

bool NumberRange::contains(double value) const {
  const bool above_min = min_exclusive ? value > min : value >= min;
  return std::isfinite(value) && above_min && value <= max;
}

std::string NumberRange::text() const {
  return (min_exclusive ? "(" : "[") + format_number(min) + ", " + format_number(max) + "]";
}

std::vector<std::string_view> split_numbers(std::string_view text) {
  std::vector<std::string_view> pieces = split_list(text, " \t\r\n,");
  std::erase(pieces, std::string_view());
  return pieces;
}

std::string format_number(double value) {
  char buffer[32];
  auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, ec == std::errc() ? ptr : buffer);
}

}  // namespace deburr
