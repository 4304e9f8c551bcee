// TOML text for job files: parsing with errors as one-line InputErrors naming
// the source and line, and the pieces a job file is written with. For the
// job readers of optimizer/ only (it brings toml++ with it).
#pragma once

#include <toml++/toml.h>
#include <string>
#include <string_view>

namespace deburr {

toml::table parse_toml_text(std::string_view text, const std::string& source);

// "<source>:<line>", the line `node` starts on, for an error's start.
std::string source_line(const std::string& source, const toml::node& node);

// `text` as a TOML string.
std::string toml_string(std::string_view text);

}  // namespace deburr
