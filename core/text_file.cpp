#include "text_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>

#include "input_error.hpp"

namespace deburr {

namespace {

// An open file descriptor, closed at the end of its scope.
class OpenFile {
 public:
  explicit OpenFile(int fd) : fd_(fd) {}
  ~OpenFile() {
    if (fd_ >= 0) close(fd_);
  }
  OpenFile(const OpenFile&) = delete;
  OpenFile& operator=(const OpenFile&) = delete;
  int fd() const { return fd_; }

 private:
  int fd_;
};

// read(2), again when a signal interrupts it.
ssize_t read_some(int fd, char* buffer, std::size_t size) {
  ssize_t n = 0;
  do {
    n = read(fd, buffer, size);
  } while (n < 0 && errno == EINTR);
  return n;
}

}  // namespace

std::string read_text_file(const std::filesystem::path& path, std::string_view what) {
  const std::string named = std::string(what) + " '" + path.string() + "'";
  const std::string failure = "cannot read " + named + ": check the path";
  // Opening a named pipe waits for a process to open it for writing, for ever
  // if none does: it is opened without waiting, and read once without waiting.
  const OpenFile file(open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
  struct stat info {};
  if (file.fd() < 0 || fstat(file.fd(), &info) != 0 || S_ISDIR(info.st_mode)) {
    throw InputError(failure);
  }
  char chunk[1 << 16];
  ssize_t n = read_some(file.fd(), chunk, sizeof chunk);
  if (n == 0 && S_ISFIFO(info.st_mode)) {  // its end at once (a writer with nothing yet: EAGAIN)
    throw InputError("cannot read " + named +
                     ": it is a pipe with nothing to read and no process writing to it: start "
                     "its writer first, or name a file");
  }
  if (n < 0 && errno != EAGAIN) throw InputError(failure);
  // From here on reads wait, for a pipe's writer as for any file.
  const int flags = fcntl(file.fd(), F_GETFL);
  if (flags < 0 || fcntl(file.fd(), F_SETFL, flags & ~O_NONBLOCK) != 0) throw InputError(failure);
  // Read in chunks and stop past the limit: a device such as /dev/zero never ends.
  std::string text;
  while (n != 0) {
    if (n > 0) text.append(chunk, static_cast<std::size_t>(n));
    if (text.size() > kMaxTextFileBytes) {
      throw InputError(named + " is larger than " + std::to_string(kMaxTextFileBytes >> 20) +
                       " MiB: is it the right file?");
    }
    n = read_some(file.fd(), chunk, sizeof chunk);
    if (n < 0) throw InputError(failure);
  }
  return text;
}

std::string_view without_utf8_bom(std::string_view text) {
  constexpr std::string_view kBom = "\xef\xbb\xbf";
  return text.starts_with(kBom) ? text.substr(kBom.size()) : text;
}

bool is_utf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto byte = [&](std::size_t at) { return static_cast<unsigned char>(text[at]); };
    const unsigned char lead = byte(i);
    int length = 0;
    char32_t code = 0;
    if (lead < 0x80) {
      ++i;
      continue;
    } else if ((lead & 0xe0) == 0xc0) {
      length = 2, code = lead & 0x1f;
    } else if ((lead & 0xf0) == 0xe0) {
      length = 3, code = lead & 0x0f;
    } else if ((lead & 0xf8) == 0xf0) {
      length = 4, code = lead & 0x07;
    } else {
      return false;
    }
    if (i + length > text.size()) return false;
    for (int k = 1; k < length; ++k) {
      if ((byte(i + k) & 0xc0) != 0x80) return false;
      code = (code << 6) | (byte(i + k) & 0x3f);
    }
    constexpr char32_t kShortest[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < kShortest[length] || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff)) {
      return false;
    }
    i += length;
  }
  return true;
}

}  // namespace deburr
