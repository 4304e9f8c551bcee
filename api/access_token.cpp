#include "access_token.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>

#include "core/input_error.hpp"

namespace deburr {

namespace {

constexpr std::size_t kTokenBytes = 32;

// kTokenBytes from the kernel's random source, in hex.
std::string random_token() {
  unsigned char bytes[kTokenBytes];
  for (std::size_t got = 0; got < sizeof bytes;) {
    const ssize_t n = getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0 && errno != EINTR) {
      throw InputError(
          fmt::format("no random bytes for a new API token: {}", std::strerror(errno)));
    }
    if (n > 0) got += static_cast<std::size_t>(n);
  }
  std::string token;
  for (const unsigned char byte : bytes) token += fmt::format("{:02x}", byte);
  return token;
}

// Refuses a token too short or not hex to be what random_token() makes: a
// word someone typed can be guessed.
void refuse_weak(const std::string& token, const std::string& path) {
  const bool hex = std::all_of(token.begin(), token.end(),
                               [](unsigned char c) { return std::isxdigit(c) != 0; });
  if (!hex || token.size() < 2 * kTokenBytes) {
    throw InputError(fmt::format(
        "the token file '{}' holds no strong token (it needs at least {} hex digits, {} random "
        "bytes, e.g. from 'openssl rand -hex {}'): replace it, or remove it to have one made",
        path, 2 * kTokenBytes, kTokenBytes, kTokenBytes));
  }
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
  refuse_weak(token, path);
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
