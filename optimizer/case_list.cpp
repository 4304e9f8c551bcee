#include "case_list.hpp"

#include <algorithm>

#include "core/input_error.hpp"
#include "optimizer/toml_text.hpp"
#include "optimizer/workpiece_set.hpp"

namespace deburr {

namespace {

// The case `item` names: a string, or a table's `case`, e.g.
// { case = "case1", settings = { Ke1 = 5000 } }.
std::string case_name_of(const toml::node& item, const std::string& source) {
  const toml::table* table = item.as_table();
  if (table == nullptr) return read_string(item, "each case", source);
  for (const auto& [key, value] : *table) {
    if (key != "case" && key != "settings") {
      throw InputError(source_line(source, value) + ": unknown key '" + std::string(key.str()) +
                       "' in a case; a case table holds case = \"case1\" or a profile path, "
                       "and settings = { ... }");
    }
  }
  const toml::node* name = table->get("case");
  if (name == nullptr) {
    throw InputError(source_line(source, item) +
                     ": a case table needs case = \"case1\" or a profile path");
  }
  return read_string(*name, "case", source);
}

// The settings of its own that a case table gives `spec`.
void read_case_settings(CaseSpec& spec, const toml::node& item, const std::string& source) {
  const toml::table* table = item.as_table();
  const toml::node* own = table ? table->get("settings") : nullptr;
  if (own == nullptr) return;
  const toml::table* settings = own->as_table();
  if (settings == nullptr) {
    throw InputError(source_line(source, *own) +
                     ": a case's settings must be a table, e.g. settings = { Ke1 = 5000 }");
  }
  for (const auto& [key, value] : *settings) {
    const std::string name(key.str());
    const double number = read_number(value, "case '" + spec.name + "': setting " + name,
                                      kSettingNumbers, false, source);
    try {
      set_case_setting(spec, name, number);
    } catch (const InputError& e) {
      throw InputError(source_line(source, value) + ": " + e.what());
    }
  }
}

// A set the generator draws: { generate = N, seed = S } gives workpieces
// 0 .. N-1 of seed S, under the job's [generator] and [settings], each named
// "seed<S>/<its name>" (drawn_case()).
std::vector<CaseSpec> drawn_set(const toml::table& table, const std::string& source,
                                const CaseSources& sources) {
  for (const auto& [key, value] : table) {
    if (key != "generate" && key != "seed") {
      throw InputError(source_line(source, value) + ": unknown key '" + std::string(key.str()) +
                       "' in a drawn set; it holds generate = <count> and seed = <seed>");
    }
  }
  const toml::node* seed_node = table.get("seed");
  if (seed_node == nullptr) {
    throw InputError(source_line(source, table) +
                     ": a drawn set needs its seed, e.g. { generate = 16, seed = 11 }: sets of "
                     "other seeds hold other workpieces");
  }
  const int count = static_cast<int>(
      read_number(*table.get("generate"), "generate", {1, kMaxWorkpieces}, true, source));
  const auto seed = static_cast<std::uint64_t>(
      read_number(*seed_node, "seed", {0, static_cast<double>(kMaxSeed)}, true, source));
  std::vector<CaseSpec> cases;
  for (WorkpieceSpec& spec : at_node(source, table, [&] {
         return generate_workpieces(sources.generator, seed, count, sources.settings);
       })) {
    const DrawnFrom drawn{seed, cases.size()};
    cases.push_back(drawn_case(std::move(spec), drawn, 0));
  }
  return cases;
}

}  // namespace

CaseSpec drawn_case(WorkpieceSpec spec, const DrawnFrom& drawn, int epoch) {
  const std::string epoch_part = epoch == 0 ? "" : "e" + std::to_string(epoch) + "/";
  const std::string name = "seed" + std::to_string(drawn.seed) + "/" + epoch_part + spec.name;
  return {name, std::move(spec.profile_csv), std::move(spec.settings), name, drawn};
}

std::vector<CaseSpec> read_case_list(const toml::node& node, const std::string& source,
                                     const CaseSources& sources) {
  const std::filesystem::path& base_dir = sources.base_dir;
  const toml::array* list = node.as_array();
  if (list == nullptr || list->empty()) {
    throw InputError(source_line(source, node) +
                     ": cases must be a non-empty list, e.g. cases = [\"case1\", \"case2\"]");
  }
  std::vector<CaseSpec> cases;
  for (const toml::node& item : *list) {
    if (item.is_table() && item.as_table()->contains("generate")) {
      for (CaseSpec& c : drawn_set(*item.as_table(), source, sources))
        cases.push_back(std::move(c));
      continue;
    }
    const std::string case_name = case_name_of(item, source);
    const auto builtins = builtin_case_names();
    if (sources.profiles == ProfileFiles::refused &&
        std::find(builtins.begin(), builtins.end(), case_name) == builtins.end()) {
      throw InputError(source_line(source, item) + ": case '" + case_name +
                       "' is not built in, and profile files are not read for this job: use "
                       "case1, case2 or case3, or submit it with deburr submit");
    }
    if (names_workpiece_set(case_name)) {
      if (item.is_table()) {
        throw InputError(source_line(source, item) + ": workpiece set '" + case_name +
                         "' gives each workpiece its settings in its manifest; name it alone");
      }
      for (CaseSpec& c :
           at_node(source, item, [&] { return workpiece_set_cases(case_name, base_dir); })) {
        cases.push_back(std::move(c));
      }
      continue;
    }
    CaseSpec spec = case_spec(case_name, base_dir);
    read_case_settings(spec, item, source);
    cases.push_back(std::move(spec));
  }
  return cases;
}

}  // namespace deburr
