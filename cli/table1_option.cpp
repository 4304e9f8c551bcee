#include "table1_option.hpp"

#include <charconv>

#include "core/input_error.hpp"

namespace deburr::cli {

std::vector<std::pair<std::string, Genes>> table1_choice(const std::string& value) {
  std::vector<std::pair<std::string, Genes>> chosen;
  if (value == "all") {
    for (int n = 1; n <= kTable1Count; ++n) {
      chosen.emplace_back("table1 " + std::to_string(n), table1_chromosome(n - 1));
    }
    return chosen;
  }
  int n = 0;
  auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
  if (ec != std::errc() || ptr != value.data() + value.size() || n < 1 || n > kTable1Count) {
    throw InputError("--table1 takes a chromosome number from 1 to 10 or 'all', not '" + value +
                     "'");
  }
  chosen.emplace_back("table1 " + value, table1_chromosome(n - 1));
  return chosen;
}

}  // namespace deburr::cli
