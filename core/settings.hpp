// Settings: every tunable number of the deburring model, the rule base and the
// score (SPEC.md sections 1-6), with the SPEC defaults. A plain value type:
// fill it, override fields by name with apply_setting(), then validate() once.
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/enum_names.hpp"
#include "core/numbers.hpp"

namespace deburr {

// The score a pass is judged by (SPEC 6).
enum class Objective {
  line,   // the finished line, sampled along x2 and quality-weighted (SPEC 6b)
  paper,  // the paper's score, sampled in time (SPEC 6a)
};

constexpr std::array<EnumName<Objective>, 2> enum_names(Objective) {
  return {{{Objective::line, "line"}, {Objective::paper, "paper"}}};
}

struct Settings {
  // Workpiece and grid (SPEC 1).
  double L = 0.05;            // length of the line along x2 [m]
  double dx = 1e-4;           // surface grid cell [m]
  double w = 1e-3;            // tool width [m]
  double burr_start = 0.005;  // start of the built-in burr span [m]
  double burr_end = 0.045;    // end of the built-in burr span [m]
  double burr_ramp = 0.005;   // length of the ramps at both ends of the span [m]

  // Environment: contact, friction, removal (SPEC 1, 3).
  double Be1 = 0.5;     // normal damping [N s/m]
  double Be2 = 0.5;     // tangential damping [N s/m]
  double Ke1 = 1e4;     // normal stiffness [N/m]
  double Ke2 = 1e4;     // tangential (stick) stiffness [N/m]
  double C_fri = 0.3;   // friction coefficient
  double kb = 5e-4;     // removal rate constant
  double sigma = 1e-3;  // removal speed offset [m/s]

  // Target impedance: initial values and bounds (SPEC 2).
  double M1 = 1, M2 = 1;       // [kg]
  double B1 = 400, B2 = 100;   // [N s/m]
  double K1 = 3e4, K2 = 5000;  // [N/m]
  double M_min = 0.05, M_max = 20;
  double B_min = 1, B_max = 5000;
  double K_min = 10, K_max = 5e4;

  // Initial state: tool position and commanded point (SPEC 2) [m].
  double x1_init = 0.399, x2_init = 0;
  double xd1_init = 0.4, xd2_init = 0;

  // Time stepping and failure limits (SPEC 4).
  double dt = 1e-4;      // physics step [s]
  double Tc = 1e-2;      // control period [s]
  int max_count = 1000;  // control instants allowed before "too_slow"
  double F_tol = 60;     // force limit [N]

  // Rule base (SPEC 5): softness and the SI scale of each table's unit.
  double softness = 0.5;
  double scale_M1 = 5e-4, scale_M2 = 1e-3;
  double scale_B1 = 1, scale_B2 = 1;
  double scale_K1 = 30, scale_K2 = 1;
  double scale_X1d = 1e-5, scale_X2d = 5e-5;
  double gene_min = -100, gene_max = 100;  // gene bounds [table units]

  // Score (SPEC 6, the paper's Table 2).
  Objective objective = Objective::line;
  double W1 = 50, W2 = 30;
  double p1 = 0.005, p2 = 0.005;
  double p3_burr = 500;   // p3 where material is left, objective paper [1/m]
  double p3_line = 5000;  // p3 where material is left, objective line [1/m]
  double p3_gouge = 200;  // p3 where the line is gouged, both objectives [1/m]
  double Flmt = -15;      // desired force [N]
  double tol = 1e-5;      // |0.4 - X01| below this counts as on the line [m]

  // The eight table scales in chromosome order M1, M2, B1, B2, K1, K2, X1d, X2d.
  std::array<double, 8> scales() const;

  // Physics steps per control period: floor(Tc/dt + 1/2).
  int steps_per_control() const;

  // Throws InputError naming the first field that is out of its range, or the
  // pair of fields that contradict each other.
  void validate() const;
};

// A field of Settings that holds a named enum (a choice, such as the objective).
using SettingChoice = ChoiceMember<Settings>;

// One named, range-checked field of Settings, for --set, job files and docs.
// A number, a whole number, or one of a few names (a choice), whose value as
// a number is the index of the name.
struct SettingField {
  std::string_view name;
  std::variant<double Settings::*, int Settings::*, SettingChoice> member;
  double min;  // a number's range; a choice's is its names
  double max;
  bool min_exclusive;  // the range is (min, max] rather than [min, max]
  std::string_view help;
  // Whether a workpiece may hold its own value of it (a process setting that
  // changes neither the grid nor the timing: optimizer/workpiece_set.hpp).
  bool per_workpiece = false;

  // The names a choice takes, in index order; empty for a number.
  std::vector<std::string_view> choices() const;
  bool is_choice() const { return std::holds_alternative<SettingChoice>(member); }
  bool is_integer() const { return std::holds_alternative<int Settings::*>(member); }
  NumberRange range() const { return {min, max, min_exclusive}; }  // a number's
};

// Every field of Settings, in declaration order.
std::span<const SettingField> setting_fields();

// The fields a workpiece may hold its own values of, in declaration order:
// Be1, Be2, Ke1, Ke2, C_fri, kb, sigma, x1_init.
std::vector<const SettingField*> per_workpiece_fields();

// The field called `name`, or nullptr.
const SettingField* find_setting(std::string_view name);

// Sets field `name` to the number in `value` (range-checked), or for a
// choice to the name in `value`. Throws InputError for an unknown field, a
// non-number, an out-of-range value or a name the choice does not have.
void apply_setting(Settings& settings, std::string_view name, std::string_view value);

// Parses "name=value" and applies it as above.
void apply_assignment(Settings& settings, std::string_view assignment);

// The field's allowed range, e.g. "(0, 0.01]" or "[0, 1]"; for a choice its
// names, e.g. "line | paper".
std::string range_text(const SettingField& field);

// The current value of a field, as a double (a choice: the name's index).
double setting_value(const Settings& settings, const SettingField& field);

// The current value as written in a job file or after --set: the number, or
// the choice's name.
std::string setting_text(const Settings& settings, const SettingField& field);

}  // namespace deburr
