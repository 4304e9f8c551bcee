// Reading a whole text file given by a user, and telling UTF-8 text.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace deburr {

// The most a user's text file (a profile, a genes file, a job file) may hold.
inline constexpr std::size_t kMaxTextFileBytes = std::size_t{16} << 20;

// The file's text. Throws InputError "cannot read <what> '<path>': check the
// path" for a missing, unreadable or folder path, one naming the limit for a
// file larger than kMaxTextFileBytes, and one for a pipe that has nothing to
// read and no process writing to it (a named pipe nobody opened), which would
// otherwise be waited for for ever. A pipe with a writer (a process
// substitution, <(gunzip -c f.gz)) is read to its end.
std::string read_text_file(const std::filesystem::path& path, std::string_view what);

// `text` without the UTF-8 byte order mark some editors write at its start
// (EF BB BF), which would otherwise be read as part of the first number.
std::string_view without_utf8_bom(std::string_view text);

// Whether `text` is well-formed UTF-8 (no overlong forms, no surrogates,
// nothing past U+10FFFF): the only text JSON, and so a stored job, can hold.
bool is_utf8(std::string_view text);

}  // namespace deburr
