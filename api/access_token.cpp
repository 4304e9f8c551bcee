#include "access_token.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>

#include "core/input_error.hpp"

namespace deburr {

namespace {

std::string random_token() {
  std::random_device entropy;
  std::string token;
  for (int i = 0; i < 8; ++i) token += fmt::format("{:08x}", entropy());
  return token;
}

// Writes a new token to `path`, which must not exist yet: written whole to a
// file of its own first, then linked into place, which fails if `path`
// exists. So of two servers starting at once, one writes and the other
// reads, and nobody ever reads a half-written token.
bool create_token_file(const std::string& path, const std::string& token) {
  const std::string draft = fmt::format("{}.{}.new", path, getpid());
  const int fd = open(draft.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW, 0600);
  if (fd < 0) {
    throw InputError(
        fmt::format("cannot create the token file '{}': {}", draft, std::strerror(errno)));
  }
  const std::string line = token + "\n";
  const bool written = write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  close(fd);
  const int linked = written ? link(draft.c_str(), path.c_str()) : -1;
  const int link_error = errno;
  unlink(draft.c_str());
  if (!written) throw InputError(fmt::format("writing the token file '{}' failed", draft));
  if (linked != 0 && link_error == EEXIST) return false;
  if (linked != 0) {
    throw InputError(
        fmt::format("cannot create the token file '{}': {}", path, std::strerror(link_error)));
  }
  return true;
}

// The text of an existing token file, which must be a regular file of this
// user that nobody else may read or write.
std::string read_token_file(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) {
    throw InputError(
        fmt::format("cannot read the token file '{}': {}", path, std::strerror(errno)));
  }
  struct stat info {};
  const bool regular = fstat(fd, &info) == 0 && S_ISREG(info.st_mode) && info.st_uid == geteuid();
  std::string text;
  char buffer[256];
  for (ssize_t n = 0; regular && (n = read(fd, buffer, sizeof buffer)) > 0;) {
    text.append(buffer, static_cast<std::size_t>(n));
  }
  close(fd);
  if (!regular) {
    throw InputError(fmt::format("the token file '{}' is not a regular file of this user", path));
  }
  if ((info.st_mode & 077) != 0) {
    throw InputError(fmt::format(
        "the token file '{}' may be read or written by others (mode {:o}): chmod 600 '{}'", path,
        info.st_mode & 0777, path));
  }
  return text;
}

}  // namespace

AccessToken load_or_create_token(const std::string& path) {
  const std::string fresh = random_token();
  if (create_token_file(path, fresh)) return {fresh, true};
  std::string token = read_token_file(path);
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
