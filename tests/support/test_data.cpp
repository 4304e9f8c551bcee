#include "support/test_data.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace deburr::test {

std::string data_path(const std::string& relative) {
  return (std::filesystem::path(DEBURR_TEST_DATA_DIR) / relative).string();
}

nlohmann::json golden_results() {
  const std::string path = data_path("golden/reference-results.json");
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot read " + path);
  return nlohmann::json::parse(file);
}

std::optional<std::string> shared_file(const std::string& relative) {
  std::filesystem::path path = std::filesystem::path(DEBURR_SHARED_DIR) / relative;
  if (!std::filesystem::exists(path)) return std::nullopt;
  return path.string();
}

}  // namespace deburr::test
