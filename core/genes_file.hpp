// Reading a chromosome from a text file: 34 numbers, whitespace or comma
// separated, in gene order (SPEC 5), after an optional UTF-8 byte order mark.
#pragma once

#include <string>
#include <string_view>

#include "rule_layout.hpp"

namespace deburr {

// Throws InputError naming the file and the problem (unreadable, a token that
// is not a finite number, or a count other than 34).
Genes load_genes_file(const std::string& path);

// The same from text already read (`source` names it in errors).
Genes parse_genes(std::string_view text, const std::string& source);

}  // namespace deburr
