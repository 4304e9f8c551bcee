// The key tables and their consumers: every job key, every setting and
// every enum name, taken from its one table, reaches every consumer. A
// consumer that skipped a row (or a key added beside the table) fails here.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "core/enum_names.hpp"
#include "core/evaluation_result.hpp"
#include "core/input_error.hpp"
#include "core/numbers.hpp"
#include "core/rule_layout.hpp"
#include "core/settings.hpp"
#include "optimizer/job.hpp"
#include "optimizer/training.hpp"
#include "storage/job_queue.hpp"
#include "storage/run_store.hpp"
#include "support/run_command.hpp"

namespace deburr {
namespace {

// The TOML value of a job key changed from its default to another the job
// accepts: a number at the other end of its range, another name, other cases.
std::string changed_value(const JobKey& key) {
  const nlohmann::json default_value = [&] {
    const nlohmann::json json = job_to_json(Job{});
    return key.table.empty() ? json[std::string(key.name)]
                             : json[std::string(key.table)][std::string(key.name)];
  }();
  if (std::holds_alternative<std::string Job::*>(key.target)) return "\"another name\"";
  if (std::holds_alternative<std::vector<CaseSpec> Job::*>(key.target)) {
    return "[\"case2\", \"case3\"]";
  }
  if (const auto* choice = std::get_if<ChoiceMember<Job>>(&key.target)) {
    const std::vector<std::string_view> names = choice->names();
    const std::size_t index = choice->get(Job{});
    return "\"" + std::string(names[(index + 1) % names.size()]) + "\"";
  }
  if (std::holds_alternative<OptionalNumber<StopCriteria>>(key.target) ||
      std::holds_alternative<OptionalNumber<Constraints>>(key.target)) {
    return key.max >= 12.5 ? "12.5" : format_number((key.min + key.max) / 2);  // a share: 0.5
  }
  // A step towards the top of the range (or the bottom, from the top): within
  // every bound between keys (es.elite <= es.population).
  const double value = default_value.get<double>();
  const double towards = value < key.max ? key.max : key.min;
  const double other =
      key.is_integer() ? value + (towards > value ? 1 : -1) : (value + towards) / 2;
  const std::string text = format_number(other);
  return key.is_integer() || text.find_first_of(".e") != std::string::npos ? text : text + ".0";
}

// The job file that sets only `key`, to `value` (and for resample, which
// draws a drawn set afresh, a drawn set to resample).
std::string job_file_setting(const JobKey& key, const std::string& value) {
  const std::string table = key.table.empty() ? "" : "[" + std::string(key.table) + "]\n";
  const std::string needed = key.name == "resample" ? "cases = [{ generate = 1, seed = 1 }]\n" : "";
  return needed + table + std::string(key.name) + " = " + value + "\n";
}

TEST(JobKeys, EveryKeyRoundTripsThroughTheJobFileTheStoredJobAndTheDefaultJobFile) {
  const std::string default_file = job_toml();
  const nlohmann::json default_json = job_to_json(Job{});
  for (const JobKey& key : job_keys()) {
    SCOPED_TRACE(key.dotted_name());
    // The parser reads it: the job it makes differs from the default.
    const Job job = parse_job_toml(job_file_setting(key, changed_value(key)), "job.toml", ".");
    const nlohmann::json json = job_to_json(job);
    ASSERT_NE(json, default_json) << "the job file's parser ignores the key";
    // The JSON writer writes it where the stored job keeps it.
    const nlohmann::json& holder = key.table.empty() ? json : json[std::string(key.table)];
    ASSERT_TRUE(holder.contains(std::string(key.name))) << json.dump();
    // The TOML writer writes it, and the parser reads that back.
    EXPECT_EQ(job_to_json(parse_job_toml(job_toml(job), "job.toml", ".")), json)
        << "the job file's writer loses the key";
    // The stored-job reader reads it back.
    EXPECT_EQ(job_to_json(job_from_json(json)), json) << "the stored job's reader loses the key";
    // --print-default-job's file holds a line for it (commented out when it
    // has no default).
    std::istringstream lines(default_file);
    std::string line, table;
    bool found = false;
    while (std::getline(lines, line)) {
      if (line.starts_with("[")) table = line.substr(1, line.find(']') - 1);
      const std::string name(key.name);
      found |= table == key.table &&
               (line.starts_with(name + " = ") || line.starts_with("# " + name + " = "));
    }
    EXPECT_TRUE(found) << "--print-default-job has no line for the key";
  }
}

TEST(JobKeys, AValueOutOfItsRangeIsRefusedByTheJobFileAndTheStoredJob) {
  for (const JobKey& key : job_keys()) {
    if (key.max == key.min || key.max >= 1e300) continue;  // no range, or any score
    if (std::holds_alternative<std::vector<CaseSpec> Job::*>(key.target)) continue;
    SCOPED_TRACE(key.dotted_name());
    const std::string above = format_number(key.max + (key.is_integer() ? 1 : key.max));
    EXPECT_THROW(parse_job_toml(job_file_setting(key, above), "job.toml", "."), InputError);
    nlohmann::json json = job_to_json(Job{});
    nlohmann::json& holder = key.table.empty() ? json : json[std::string(key.table)];
    holder[std::string(key.name)] = key.max + (key.is_integer() ? 1 : key.max);
    EXPECT_THROW(job_from_json(json), InputError);
  }
}

// A range open at its min (cvar_alpha's (0, 1]) refuses the min itself in
// both readers and in validation, and says so with its round bracket; every
// number of the range above it is taken.
TEST(JobKeys, ARangeOpenAtItsMinRefusesTheMinItself) {
  int open = 0;
  for (const JobKey& key : job_keys()) {
    if (!key.min_exclusive) continue;
    SCOPED_TRACE(key.dotted_name());
    ++open;
    const std::string message = key.dotted_name() + " = " + format_number(key.min) +
                                " is out of range: it must be in (" + format_number(key.min) +
                                ", " + format_number(key.max) + "]";
    try {
      parse_job_toml(job_file_setting(key, format_number(key.min)), "job.toml", ".");
      ADD_FAILURE() << "the job file took the min";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                "job.toml:" + std::to_string(key.table.empty() ? 1 : 2) + ": " + message);
    }
    nlohmann::json json = job_to_json(Job{});
    nlohmann::json& holder = key.table.empty() ? json : json[std::string(key.table)];
    holder[std::string(key.name)] = key.min;
    try {
      job_from_json(json);
      ADD_FAILURE() << "the stored job took the min";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "the stored job is not valid: " + message);
    }
    holder[std::string(key.name)] = std::nextafter(key.min, key.max);
    EXPECT_NO_THROW(job_from_json(json));
  }
  EXPECT_GT(open, 0) << "no key's range is open at its min";
}

TEST(JobKeys, PrintDefaultJobPrintsTheDefaultJobFile) {
  const test::CommandResult printed = test::run_deburr({"train", "--print-default-job"});
  ASSERT_EQ(printed.status, 0) << printed.err;
  EXPECT_EQ(printed.out, job_toml());
}

TEST(SettingsTable, EverySettingIsListedByDeburrSettingsAndWrittenToTheJob) {
  const test::CommandResult listed = test::run_deburr({"settings"});
  ASSERT_EQ(listed.status, 0) << listed.err;
  const test::CommandResult json = test::run_deburr({"settings", "--json"});
  ASSERT_EQ(json.status, 0) << json.err;
  std::set<std::string> json_names;
  for (const nlohmann::json& entry : nlohmann::json::parse(json.out)) {
    json_names.insert(entry["name"].get<std::string>());
  }
  const std::string file = job_toml();
  const nlohmann::json stored = job_to_json(Job{});
  for (const SettingField& field : setting_fields()) {
    const std::string name(field.name);
    SCOPED_TRACE(name);
    EXPECT_NE(listed.out.find("\n" + name + " "), std::string::npos) << "not in deburr settings";
    EXPECT_TRUE(json_names.count(name)) << "not in deburr settings --json";
    EXPECT_NE(file.find("\n" + name + " = "), std::string::npos) << "not in the job file";
    EXPECT_TRUE(stored["settings"].contains(name)) << "not in the stored job";
  }
  EXPECT_EQ(json_names.size(), setting_fields().size());
}

TEST(SettingsTable, EveryChoiceTakesEachOfItsNamesAndShowsItBack) {
  for (const SettingField& field : setting_fields()) {
    for (std::string_view name : field.choices()) {
      SCOPED_TRACE(std::string(field.name) + " = " + std::string(name));
      Settings settings;
      apply_setting(settings, field.name, name);
      EXPECT_EQ(setting_text(settings, field), name);
      EXPECT_NO_THROW(settings.validate());
    }
  }
}

// Every name of E's table parses back to its value, each value has one name,
// and the table holds every value from 0 to its size (so one left out of the
// middle shows).
template <NamedEnum E>
void expect_names_round_trip() {
  std::set<std::string_view> names;
  std::set<int> values;
  for (const EnumName<E>& entry : enum_names(E{})) {
    EXPECT_EQ(parse_enum<E>(entry.name), entry.value) << entry.name;
    EXPECT_EQ(enum_name(entry.value), entry.name);
    EXPECT_LT(enum_index(entry.value), enum_names(E{}).size());
    names.insert(entry.name);
    values.insert(static_cast<int>(entry.value));
  }
  const int size = static_cast<int>(enum_names(E{}).size());
  EXPECT_EQ(names.size(), enum_names(E{}).size()) << "two values share a name";
  EXPECT_EQ(values.size(), enum_names(E{}).size()) << "a value has two names";
  EXPECT_EQ(*values.begin(), 0);
  EXPECT_EQ(*values.rbegin(), size - 1);
  EXPECT_FALSE(parse_enum<E>("no such name"));
}

TEST(EnumNames, EveryNameParsesBackToItsValue) {
  expect_names_round_trip<Objective>();
  expect_names_round_trip<FailReason>();
  expect_names_round_trip<RuleInput>();
  expect_names_round_trip<Aggregation>();
  expect_names_round_trip<StopReason>();
  expect_names_round_trip<Backend>();
  expect_names_round_trip<OptimizerKind>();
  expect_names_round_trip<JobState>();
  expect_names_round_trip<RunStatus>();
}

TEST(EnumNames, AChoiceNameNotInTheTableIsAOneLineError) {
  try {
    parse_choice<OptimizerKind>("optimizer", "pso");
    ADD_FAILURE() << "pso was accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "optimizer 'pso' is not known; optimizer must be \"es\" or \"cmaes\"");
  }
}

}  // namespace
}  // namespace deburr
