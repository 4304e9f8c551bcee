#include "access_token.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>

#include "core/input_error.hpp"
#include "core/text_file.hpp"

namespace deburr {

namespace {

std::string random_token() {
  std::random_device entropy;
  std::string token;
  for (int i = 0; i < 8; ++i) token += fmt::format("{:08x}", entropy());
  return token;
}

// Writes a new token to `path`, which must not exist yet (O_EXCL: of two
// servers starting at once, one writes and the other reads).
bool create_token_file(const std::string& path, const std::string& token) {
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0) {
    if (errno == EEXIST) return false;
    throw InputError(
        fmt::format("cannot create the token file '{}': {}", path, std::strerror(errno)));
  }
  const std::string line = token + "\n";
  const bool written = write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  close(fd);
  if (!written) throw InputError(fmt::format("writing the token file '{}' failed", path));
  return true;
}

}  // namespace

AccessToken load_or_create_token(const std::string& path) {
  const std::string fresh = random_token();
  if (create_token_file(path, fresh)) return {fresh, true};
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) {
    throw InputError(
        fmt::format("cannot read the token file '{}': {}", path, std::strerror(errno)));
  }
  if ((info.st_mode & 077) != 0) {
    throw InputError(fmt::format(
        "the token file '{}' may be read or written by others (mode {:o}): chmod 600 '{}'", path,
        info.st_mode & 0777, path));
  }
  std::string token = read_text_file(path, "token file");
  while (!token.empty() && (token.back() == '\n' || token.back() == '\r' || token.back() == ' ')) {
    token.pop_back();
  }
  if (token.empty()) {
    throw InputError(
        fmt::format("the token file '{}' is empty: remove it to have a new token made", path));
  }
  return {token, false};
}

bool token_matches(const std::string& given, const std::string& token) {
  unsigned char differ = given.size() == token.size() ? 0 : 1;
  for (std::size_t i = 0; i < given.size(); ++i) {
    differ |= static_cast<unsigned char>(given[i] ^ token[i % token.size()]);
  }
  return differ == 0;
}

}  // namespace deburr
