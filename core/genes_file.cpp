#include "genes_file.hpp"

#include "input_error.hpp"
#include "numbers.hpp"
#include "text_file.hpp"

namespace deburr {

Genes parse_genes(std::string_view text, const std::string& source) {
  std::vector<std::string_view> tokens = split_numbers(without_utf8_bom(text));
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
  return parse_genes(read_text_file(path, "genes file"), path);
}

}  // namespace deburr
