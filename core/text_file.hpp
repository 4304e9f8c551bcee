// Reading a whole text file given by a user.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace deburr {

// The file's text. Throws InputError "cannot read <what> '<path>': check the
// path" for a missing, unreadable or folder path.
std::string read_text_file(const std::filesystem::path& path, std::string_view what);

}  // namespace deburr
