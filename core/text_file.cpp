#include "text_file.hpp"

#include <fstream>
#include <sstream>

#include "input_error.hpp"

namespace deburr {

std::string read_text_file(const std::filesystem::path& path, std::string_view what) {
  std::string failure = "cannot read ";
  failure.append(what).append(" '").append(path.string()).append("': check the path");
  std::ifstream file(path);
  if (!file || std::filesystem::is_directory(path)) throw InputError(failure);
  std::stringstream text;
  text << file.rdbuf();
  if (file.bad()) throw InputError(failure);
  return text.str();
}

}  // namespace deburr
