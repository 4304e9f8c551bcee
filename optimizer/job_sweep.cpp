#include "job_sweep.hpp"

#include <fmt/format.h>

#include <sstream>

#include "core/input_error.hpp"
#include "core/numbers.hpp"
#include "optimizer/toml_text.hpp"

namespace deburr {

namespace {

struct SweptKey {
  std::string path;  // "seed" or "table.key"
  toml::array values;
};

// `path` set to `value` in `root`, creating its table if needed.
void assign(toml::table& root, const std::string& path, const toml::node& value,
            const std::string& source) {
  const std::size_t dot = path.find('.');
  toml::table* table = &root;
  std::string key = path;
  if (dot != std::string::npos) {
    const std::string name = path.substr(0, dot);
    key = path.substr(dot + 1);
    if (key.empty() || key.find('.') != std::string::npos || name.empty()) {
      throw InputError(
          fmt::format("{}: sweep key '{}' is not a job key: use 'name' or "
                      "'table.name', e.g. 'es.population'",
                      source, path));
    }
    if (!root.contains(name)) root.insert(name, toml::table{});
    table = root[name].as_table();
    if (!table) {
      throw InputError(
          fmt::format("{}: sweep key '{}': '{}' is not a table of the job", source, path, name));
    }
  }
  value.visit([&](const auto& v) { table->insert_or_assign(key, v); });
}

// A swept value as a job's name shows it: floating-point numbers in their
// shortest form (0.0002, where TOML's writer gives 0.00020000000000000001).
std::string value_text(const toml::node& value) {
  if (value.is_floating_point()) return format_number(**value.as_floating_point());
  std::ostringstream out;
  value.visit([&](const auto& v) { out << toml::toml_formatter(v); });
  std::string text = out.str();
  if (text.size() >= 2 && (text.front() == '"' || text.front() == '\'') &&
      text.back() == text.front()) {
    text = text.substr(1, text.size() - 2);
  }
  return text;
}

}  // namespace

JobSweep parse_job_sweep(std::string_view text, const std::string& source,
                         const std::filesystem::path& base_dir, ProfileFiles profiles) {
  const toml::table root = parse_toml_text(text, source);
  const toml::table* sweep = root["sweep"].as_table();
  if (!root.contains("sweep")) {
    return {{}, {{parse_job_toml(text, source, base_dir, profiles), "", std::string(text)}}};
  }
  if (!sweep)
    throw InputError(source + ": sweep must be a table of lists, e.g. [sweep] seed = [1, 2]");
  std::vector<SweptKey> keys;
  std::size_t combinations = 1;
  for (const auto& [key, node] : *sweep) {
    const toml::array* values = node.as_array();
    const std::string path(key.str());
    if (!values || values->empty()) {
      throw InputError(
          fmt::format("{}: sweep.{} must be a list of one value or more, e.g. "
                      "{} = [1, 2]",
                      source, path, path));
    }
    // A table (or a list) as a value would replace the job's own, every key
    // the file gives it falling back to its default.
    for (const toml::node& value : *values) {
      if (value.is_table() || value.is_array()) {
        throw InputError(
            fmt::format("{}: sweep.{} holds a {}: a sweep lists single values of one key, e.g. "
                        "\"stop.max_generations\" = [50, 100]",
                        source, path, value.is_table() ? "table" : "list"));
      }
    }
    SweptKey& swept = keys.emplace_back();
    swept.path = path;
    swept.values = *values;
    combinations *= values->size();
    if (combinations > kMaxSweepJobs) {
      throw InputError(fmt::format("{}: the sweep makes more than {} jobs: sweep fewer values",
                                   source, kMaxSweepJobs));
    }
  }
  toml::table base = root;
  base.erase("sweep");
  JobSweep result;
  for (const SweptKey& key : keys) result.keys.push_back(key.path);
  std::vector<std::size_t> at(keys.size(), 0);
  for (std::size_t n = 0; n < combinations; ++n) {
    toml::table combination = base;
    std::string label;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const toml::node& value = *keys[k].values.get(at[k]);
      assign(combination, keys[k].path, value, source);
      label += fmt::format("{}{}={}", label.empty() ? "" : " ", keys[k].path, value_text(value));
    }
    std::ostringstream toml_text;
    toml_text << toml::toml_formatter(combination) << '\n';
    const std::string where = fmt::format("{} ({})", source, label);
    result.jobs.push_back(
        {parse_job_toml(toml_text.str(), where, base_dir, profiles), label, toml_text.str()});
    for (std::size_t k = keys.size(); k-- > 0;) {  // the last key varies fastest
      if (++at[k] < keys[k].values.size()) break;
      at[k] = 0;
    }
  }
  return result;
}

}  // namespace deburr
