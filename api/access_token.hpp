// The bearer token of the HTTP API's write endpoints, kept in a file only its
// owner may read: generated on first use, read back after.
#pragma once

#include <string>

namespace deburr {

struct AccessToken {
  std::string token;
  bool created = false;  // generated now, so shown to the user this once
};

// The token in the file at `path`, or, when there is no such file, a new one
// (32 random bytes in hex) written to it with mode 0600. InputError for a
// file others may read or write (it is refused: chmod 600 it), one whose
// token is weaker than that (fewer than 64 hex digits, or not hex), or one
// that cannot be read or written.
AccessToken load_or_create_token(const std::string& path);

// Whether `given` equals `token`, in a time that does not depend on where
// they differ.
bool token_matches(const std::string& given, const std::string& token);

}  // namespace deburr
