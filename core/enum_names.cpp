#include "enum_names.hpp"

namespace deburr {

std::string quoted_alternatives(const std::vector<std::string_view>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += i + 1 == names.size() ? " or " : ", ";
    text += "\"" + std::string(names[i]) + "\"";
  }
  return text;
}

std::string unknown_name(std::string_view what, std::string_view value,
                         const std::vector<std::string_view>& names) {
  return std::string(what) + " '" + std::string(value) + "' is not known; " + std::string(what) +
         " must be " + quoted_alternatives(names);
}

}  // namespace deburr
