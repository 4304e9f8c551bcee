// TOML text for the readers of optimizer/ (job files, workpiece manifests
// and generator tables): parsing with errors as one-line InputErrors naming
// the source and line, and the pieces a job file is written with. For
// optimizer/ only (it brings toml++ with it).
#pragma once

#include <toml++/toml.h>

#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "core/input_error.hpp"
#include "core/numbers.hpp"

namespace deburr {

toml::table parse_toml_text(std::string_view text, const std::string& source);

// "<source>:<line>" of `node`, as an error names where it is.
inline std::string source_line(const std::string& source, const toml::node& node) {
  return source + ":" + std::to_string(node.source().begin.line);
}

// The finite number `node` holds, an integer or a float; nothing for any
// other node, NaN and the infinities.
inline std::optional<double> finite_toml_number(const toml::node& node) {
  if (!node.is_integer() && !node.is_floating_point()) return std::nullopt;
  const std::optional<double> value = node.value<double>();
  if (!value || !std::isfinite(*value)) return std::nullopt;
  return value;
}

// What `check` returns; an InputError it throws is given the place of
// `node` in `source` ("<source>:<line>: ...").
template <class Check>
decltype(auto) at_node(const std::string& source, const toml::node& node, Check check) {
  try {
    return check();
  } catch (const InputError& e) {
    throw InputError(source_line(source, node) + ": " + e.what());
  }
}

// `text` as a TOML string.
std::string toml_string(std::string_view text);

// The numbers a setting is read as before its own range is checked
// (apply_setting): any finite one.
inline constexpr NumberRange kSettingNumbers{-1e300, 1e300};

// The number `node` holds, range-checked, and whole if `integer`. Throws
// InputError naming `source`, the line and `name`.
double read_number(const toml::node& node, const std::string& name, const NumberRange& range,
                   bool integer, const std::string& source);

// The string `node` holds. Throws InputError naming `source`, the line and
// `name`.
std::string read_string(const toml::node& node, const std::string& name, const std::string& source);

struct GeneratorConfig;  // optimizer/workpiece_generator.hpp

// The generator configuration a [generator] table holds (of a job file, a
// manifest or a --config file), every key checked: InputErrors name `source`
// and the key's line.
GeneratorConfig generator_config_from_toml(const toml::table& table, const std::string& source);

}  // namespace deburr
