// The --table1 option's value: a chromosome number 1-10, or "all".
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/rule_layout.hpp"

namespace deburr::cli {

// The chosen Table-1 chromosomes, each labelled "table1 N". Throws InputError
// for anything but 1..10 or "all".
std::vector<std::pair<std::string, Genes>> table1_choice(const std::string& value);

}  // namespace deburr::cli
