#include "genes_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "input_error.hpp"
#include "numbers.hpp"

namespace deburr {

Genes parse_genes(std::string_view text, const std::string& source) {
  std::vector<std::string_view> tokens = split_numbers(text);
  if (tokens.size() != kGeneCount) {
    throw InputError(source + ": expected " + std::to_string(kGeneCount) + " numbers, found " +
                     std::to_string(tokens.size()));
  }
  Genes genes{};
  for (int i = 0; i < kGeneCount; ++i) {
    std::optional<double> value = parse_finite(tokens[i]);
    if (!value) {
      throw InputError(source + ": gene " + std::to_string(i + 1) + " '" + std::string(tokens[i]) +
                       "' is not a finite number");
    }
    genes[i] = *value;
  }
  return genes;
}

Genes load_genes_file(const std::string& path) {
  std::ifstream file(path);
  if (!file || std::filesystem::is_directory(path)) {
    throw InputError("cannot read genes file '" + path + "': check the path");
  }
  std::stringstream text;
  text << file.rdbuf();
  return parse_genes(text.str(), path);
}

}  // namespace deburr
