#include "core/settings.hpp"

#include <gtest/gtest.h>

#include "core/input_error.hpp"
#include "support/error_message.hpp"

namespace deburr {
namespace {

TEST(Settings, DefaultsAreValidAndMatchTheSpec) {
  Settings s;
  EXPECT_NO_THROW(s.validate());
  EXPECT_EQ(s.steps_per_control(), 100);
  EXPECT_EQ(s.Ke1, 1e4);
  EXPECT_EQ(s.softness, 0.5);
  EXPECT_EQ(s.max_count, 1000);
}

TEST(Settings, EveryFieldIsSettableByName) {
  for (const SettingField& field : setting_fields()) {
    Settings s;
    if (field.is_choice()) {
      const std::string last(field.choices().back());
      apply_setting(s, field.name, last);
      EXPECT_EQ(setting_text(s, field), last) << field.name;
      continue;
    }
    double value = field.max;
    apply_setting(s, field.name, std::to_string(value));
    EXPECT_DOUBLE_EQ(setting_value(s, field), value) << field.name;
  }
}

// The process settings, which change neither the grid nor the timing of a
// pass, may differ from workpiece to workpiece; no other.
TEST(Settings, OnlyTheProcessSettingsMayDifferPerWorkpiece) {
  std::vector<std::string_view> names;
  for (const SettingField* field : per_workpiece_fields()) names.push_back(field->name);
  const std::vector<std::string_view> expected = {"Be1",   "Be2", "Ke1",   "Ke2",
                                                  "C_fri", "kb",  "sigma", "x1_init"};
  EXPECT_EQ(names, expected);
  EXPECT_TRUE(find_setting("Ke1")->per_workpiece);
  EXPECT_FALSE(find_setting("dt")->per_workpiece);
}

TEST(Settings, TheObjectiveIsANamedChoiceDefaultingToLine) {
  Settings s;
  EXPECT_EQ(s.objective, Objective::line);
  EXPECT_EQ(s.p3_line, 5000);
  apply_assignment(s, "objective=paper");
  EXPECT_EQ(s.objective, Objective::paper);
  apply_assignment(s, "objective=line");
  EXPECT_EQ(s.objective, Objective::line);
  EXPECT_EQ(range_text(*find_setting("objective")), "line | paper");
  for (const char* bad : {"objective=Paper", "objective=0", "objective="}) {
    try {
      apply_assignment(s, bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("line | paper"), std::string::npos) << e.what();
    }
  }
}

TEST(Settings, StepCountsAreBounded) {
  Settings s;
  s.dt = 1e-12;
  s.Tc = 10;  // 1e13 steps per period: more than an int holds
  EXPECT_THROW(s.validate(), InputError);
  s = Settings{};
  s.dt = 1e-9;  // 1e7 steps per period
  EXPECT_THROW(s.validate(), InputError);
  s = Settings{};
  s.dt = 1e-6;  // 1e4 steps per period, 1e7 per pass: allowed
  EXPECT_NO_THROW(s.validate());
  s.max_count = 100000;  // 1e9 per pass
  try {
    s.validate();
    ADD_FAILURE() << "1e9 steps per pass were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at most 1e8"), std::string::npos) << e.what();
  }
}

TEST(Settings, ALineWithoutACellIsRefused) {
  Settings s;
  s.dx = 1e-3;
  s.L = 4e-4;  // below dx/2: the first cell's centre lies past L
  s.x2_init = 0;
  EXPECT_THROW(s.validate(), InputError);
  s.L = 5e-4;
  EXPECT_NO_THROW(s.validate());
}

TEST(Settings, AssignmentsChangeTheNamedField) {
  Settings s;
  apply_assignment(s, "kb=2e-4");
  apply_assignment(s, "softness=0");
  apply_assignment(s, "Ke1=1e5");
  apply_assignment(s, "max_count=50");
  EXPECT_EQ(s.kb, 2e-4);
  EXPECT_EQ(s.softness, 0);
  EXPECT_EQ(s.Ke1, 1e5);
  EXPECT_EQ(s.max_count, 50);
}

TEST(Settings, BadAssignmentsNameTheProblem) {
  Settings s;
  EXPECT_NE(test::message_of<InputError>([&] {
              apply_assignment(s, "bogus=1");
            }).find("unknown setting 'bogus'"),
            std::string::npos);
  EXPECT_NE(test::message_of<InputError>([&] {
              apply_assignment(s, "kb=fast");
            }).find("not a finite number"),
            std::string::npos);
  EXPECT_NE(test::message_of<InputError>([&] {
              apply_assignment(s, "kb=nan");
            }).find("not a finite number"),
            std::string::npos);
  std::string range = test::message_of<InputError>([&] { apply_assignment(s, "softness=1.5"); });
  EXPECT_NE(range.find("softness"), std::string::npos);
  EXPECT_NE(range.find("[0, 1]"), std::string::npos);
  EXPECT_NE(test::message_of<InputError>([&] { apply_assignment(s, "dx=0"); }).find("(0, 0.01]"),
            std::string::npos);
  EXPECT_NE(test::message_of<InputError>([&] {
              apply_assignment(s, "max_count=2.5");
            }).find("whole number"),
            std::string::npos);
  EXPECT_NE(test::message_of<InputError>([&] { apply_assignment(s, "kb"); }).find("name=value"),
            std::string::npos);
  EXPECT_EQ(s.kb, Settings{}.kb);  // nothing was applied
}

TEST(Settings, ValidateNamesContradictoryFields) {
  Settings s;
  s.M_min = 30;
  EXPECT_NE(test::message_of<InputError>([&] { s.validate(); }).find("M_min"), std::string::npos);
  s = Settings{};
  s.Tc = 1e-5;
  EXPECT_NE(test::message_of<InputError>([&] { s.validate(); }).find("dt"), std::string::npos);
  s = Settings{};
  s.x2_init = 0.06;
  EXPECT_NE(test::message_of<InputError>([&] { s.validate(); }).find("x2_init"), std::string::npos);
  s = Settings{};
  s.W1 = 80;
  EXPECT_NE(test::message_of<InputError>([&] { s.validate(); }).find("W1 + W2"), std::string::npos);
  s = Settings{};
  s.softness = -1;  // set directly, bypassing apply_setting
  EXPECT_NE(test::message_of<InputError>([&] { s.validate(); }).find("softness"),
            std::string::npos);
}

}  // namespace
}  // namespace deburr
