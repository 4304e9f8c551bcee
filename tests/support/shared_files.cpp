#include "support/shared_files.hpp"

#include <filesystem>
#include <fstream>

namespace deburr::test {

std::optional<std::string> shared_file(const std::string& relative) {
  std::filesystem::path path = std::filesystem::path(DEBURR_SHARED_DIR) / relative;
  if (!std::filesystem::exists(path)) return std::nullopt;
  return path.string();
}

std::optional<nlohmann::json> golden_results() {
  std::optional<std::string> path = shared_file("golden/reference-results.json");
  if (!path) return std::nullopt;
  std::ifstream file(*path);
  return nlohmann::json::parse(file);
}

}  // namespace deburr::test
