#include "text_file.hpp"

#include <fstream>
#include <sstream>

#include "input_error.hpp"

namespace deburr {

std::string read_text_file(const std::filesystem::path& path, std::string_view what) {
  std::string failure = "cannot read ";
  failure.append(what).append(" '").append(path.string()).append("': check the path");
  std::ifstream file(path, std::ios::binary);
  if (!file || std::filesystem::is_directory(path)) throw InputError(failure);
  // Read in chunks and stop past the limit: a device such as /dev/zero never ends.
  std::string text;
  char chunk[1 << 16];
  while (file.read(chunk, sizeof chunk) || file.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(file.gcount()));
    if (text.size() > kMaxTextFileBytes) {
      throw InputError(std::string(what) + " '" + path.string() + "' is larger than " +
                       std::to_string(kMaxTextFileBytes >> 20) + " MiB: is it the right file?");
    }
  }
  if (file.bad()) throw InputError(failure);
  return text;
}

}  // namespace deburr
