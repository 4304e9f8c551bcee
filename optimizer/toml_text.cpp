#include "toml_text.hpp"

#include "core/input_error.hpp"
#include "optimizer/job.hpp"

namespace deburr {

toml::table parse_toml_text(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source + ":" + std::to_string(e.source().begin.line) + ": " +
                     std::string(e.description()));
  }
}

std::string toml_string(std::string_view text) {
  std::string quoted = "\"";
  quoted += text;
  quoted += '"';
  return quoted;
}

double read_number(const toml::node& node, const std::string& name, const NumberRange& range,
                   bool integer, const std::string& source) {
  std::optional<double> value;
  if (integer) {
    if (node.is_integer()) value = static_cast<double>(*node.value<std::int64_t>());
  } else if (node.is_integer() || node.is_floating_point()) {
    value = node.value<double>();
  }
  if (!value) {
    throw InputError(source_line(source, node) + ": " + name + " must be " +
                     (integer ? "a whole number" : "a number"));
  }
  if (!range.contains(*value)) {
    throw InputError(source_line(source, node) + ": " + out_of_range(name, *value, range));
  }
  return *value;
}

std::string read_string(const toml::node& node, const std::string& name,
                        const std::string& source) {
  std::optional<std::string> value = node.value<std::string>();
  if (!value) throw InputError(source_line(source, node) + ": " + name + " must be a string");
  return *value;
}

}  // namespace deburr
