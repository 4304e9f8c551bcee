// TOML text parsed for a job file, with parse errors as one-line InputErrors
// naming the source and line. For the job readers of optimizer/ only (it
// brings toml++ with it).
#pragma once

#include <toml++/toml.h>
#include <string>
#include <string_view>

namespace deburr {

toml::table parse_toml_text(std::string_view text, const std::string& source);

}  // namespace deburr
