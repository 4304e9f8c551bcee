#include "settings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "input_error.hpp"
#include "numbers.hpp"

namespace deburr {

namespace {

constexpr double kBig = 1e9;

// Marks a row whose setting a workpiece may hold a value of its own for.
constexpr bool kPerWorkpiece = true;

// Every field with its allowed range. A range that is open at the bottom is
// marked by min_exclusive; the top is always inclusive. The process settings
// marked kPerWorkpiece may differ from workpiece to workpiece: they change
// neither the grid nor the timing of a pass.
const SettingField kFields[] = {
    {"L", &Settings::L, 0, 10, true, "length of the line along x2 [m]"},
    {"dx", &Settings::dx, 0, 0.01, true, "surface grid cell [m]"},
    {"w", &Settings::w, 0, 0.1, true, "tool width [m]"},
    {"burr_start", &Settings::burr_start, 0, 10, false, "start of the built-in burr span [m]"},
    {"burr_end", &Settings::burr_end, 0, 10, false, "end of the built-in burr span [m]"},
    {"burr_ramp", &Settings::burr_ramp, 0, 10, true,
     "ramp length at both ends of the burr span [m]"},
    {"Be1", &Settings::Be1, 0, kBig, false, "normal damping of the workpiece [N s/m]",
     kPerWorkpiece},
    {"Be2", &Settings::Be2, 0, kBig, false, "tangential damping of the workpiece [N s/m]",
     kPerWorkpiece},
    {"Ke1", &Settings::Ke1, 0, kBig, true, "normal stiffness of the workpiece [N/m]",
     kPerWorkpiece},
    {"Ke2", &Settings::Ke2, 0, kBig, true, "tangential stick stiffness [N/m]", kPerWorkpiece},
    {"C_fri", &Settings::C_fri, 0, 10, false, "friction coefficient", kPerWorkpiece},
    {"kb", &Settings::kb, 0, 1, false, "removal rate constant", kPerWorkpiece},
    {"sigma", &Settings::sigma, 0, 1, true, "removal speed offset [m/s]", kPerWorkpiece},
    {"M1", &Settings::M1, 0, kBig, true, "initial target mass, normal axis [kg]"},
    {"M2", &Settings::M2, 0, kBig, true, "initial target mass, tangential axis [kg]"},
    {"B1", &Settings::B1, 0, kBig, false, "initial target damping, normal axis [N s/m]"},
    {"B2", &Settings::B2, 0, kBig, false, "initial target damping, tangential axis [N s/m]"},
    {"K1", &Settings::K1, 0, kBig, false, "initial target stiffness, normal axis [N/m]"},
    {"K2", &Settings::K2, 0, kBig, false, "initial target stiffness, tangential axis [N/m]"},
    {"M_min", &Settings::M_min, 0, kBig, true, "lower bound of M [kg]"},
    {"M_max", &Settings::M_max, 0, kBig, true, "upper bound of M [kg]"},
    {"B_min", &Settings::B_min, 0, kBig, false, "lower bound of B [N s/m]"},
    {"B_max", &Settings::B_max, 0, kBig, false, "upper bound of B [N s/m]"},
    {"K_min", &Settings::K_min, 0, kBig, false, "lower bound of K [N/m]"},
    {"K_max", &Settings::K_max, 0, kBig, false, "upper bound of K [N/m]"},
    {"x1_init", &Settings::x1_init, 0.35, 0.45, false, "initial tool position, normal axis [m]",
     kPerWorkpiece},
    {"x2_init", &Settings::x2_init, -0.01, 10, false, "initial tool position along the line [m]"},
    {"xd1_init", &Settings::xd1_init, -kBig, kBig, false,
     "initial commanded point, normal axis [m]"},
    {"xd2_init", &Settings::xd2_init, -kBig, kBig, false,
     "initial commanded point along the line [m]"},
    {"dt", &Settings::dt, 0, 0.1, true, "physics step [s]"},
    {"Tc", &Settings::Tc, 0, 10, true, "control period [s]"},
    {"max_count", &Settings::max_count, 1, 1e6, false, "control instants allowed before too_slow"},
    {"F_tol", &Settings::F_tol, 0, kBig, true, "force limit [N]"},
    {"softness", &Settings::softness, 0, 1, false,
     "fuzzy softening of the rule boundaries (0: crisp)"},
    {"scale_M1", &Settings::scale_M1, -kBig, kBig, false, "SI value of one M1 table unit [kg]"},
    {"scale_M2", &Settings::scale_M2, -kBig, kBig, false, "SI value of one M2 table unit [kg]"},
    {"scale_B1", &Settings::scale_B1, -kBig, kBig, false, "SI value of one B1 table unit [N s/m]"},
    {"scale_B2", &Settings::scale_B2, -kBig, kBig, false, "SI value of one B2 table unit [N s/m]"},
    {"scale_K1", &Settings::scale_K1, -kBig, kBig, false, "SI value of one K1 table unit [N/m]"},
    {"scale_K2", &Settings::scale_K2, -kBig, kBig, false, "SI value of one K2 table unit [N/m]"},
    {"scale_X1d", &Settings::scale_X1d, -kBig, kBig, false, "SI value of one X1d table unit [m]"},
    {"scale_X2d", &Settings::scale_X2d, -kBig, kBig, false, "SI value of one X2d table unit [m]"},
    {"gene_min", &Settings::gene_min, -1e6, 1e6, false, "lower gene bound [table units]"},
    {"gene_max", &Settings::gene_max, -1e6, 1e6, false, "upper gene bound [table units]"},
    {"objective", choice_member<&Settings::objective>(), 0, 0, false,
     "the score: line (the finished line, default) or paper (the paper's, sampled in time)"},
    {"W1", &Settings::W1, 0, 100, false, "weight of the position score"},
    {"W2", &Settings::W2, 0, 100, false, "weight of the force score"},
    {"p1", &Settings::p1, 0, kBig, false, "force score multiplier [1/N^2]"},
    {"p2", &Settings::p2, 0, kBig, false, "time term multiplier"},
    {"p3_burr", &Settings::p3_burr, 0, kBig, false,
     "position score multiplier where burr is left, objective paper [1/m]"},
    {"p3_line", &Settings::p3_line, 0, kBig, false,
     "position score multiplier where burr is left, objective line [1/m]"},
    // At most 1e4: the deepest gouge a pass can leave is 0.05 m (the
    // instability window), and exp(1e4 * 0.05) summed over 1e7 cells stays finite.
    {"p3_gouge", &Settings::p3_gouge, 0, 1e4, false,
     "position score multiplier where gouged [1/m]"},
    {"Flmt", &Settings::Flmt, -kBig, kBig, false, "desired force [N]"},
    {"tol", &Settings::tol, 0, 1, false, "distance from the line that counts as on it [m]"},
};

}  // namespace

std::vector<std::string_view> SettingField::choices() const {
  if (const auto* choice = std::get_if<SettingChoice>(&member)) return choice->names();
  return {};
}

std::string range_text(const SettingField& field) {
  if (field.is_choice()) {
    std::string names;
    for (std::string_view name : field.choices()) {
      names += (names.empty() ? "" : " | ") + std::string(name);
    }
    return names;
  }
  return field.range().text();
}

namespace {

bool in_range(const SettingField& field, double value) {
  if (field.is_choice()) return value >= 0 && value < static_cast<double>(field.choices().size());
  return field.range().contains(value);
}

// Throws unless `low` <= `high` for two fields called low_name and high_name.
void require_order(double low, double high, std::string_view low_name, std::string_view high_name,
                   std::string_view how = "must not exceed") {
  if (low > high) {
    throw InputError("setting " + std::string(low_name) + " = " + format_number(low) + " " +
                     std::string(how) + " " + std::string(high_name) + " = " + format_number(high));
  }
}

}  // namespace

std::array<double, 8> Settings::scales() const {
  return {scale_M1, scale_M2, scale_B1, scale_B2, scale_K1, scale_K2, scale_X1d, scale_X2d};
}

int Settings::steps_per_control() const { return static_cast<int>(std::floor(Tc / dt + 0.5)); }

void Settings::validate() const {
  for (const SettingField& field : kFields) {
    double value = setting_value(*this, field);
    if (!in_range(field, value)) {
      throw InputError("setting " + std::string(field.name) + " = " + format_number(value) +
                       " is out of range: it must be in " + range_text(field));
    }
  }
  require_order(M_min, M_max, "M_min", "M_max");
  require_order(B_min, B_max, "B_min", "B_max");
  require_order(K_min, K_max, "K_min", "K_max");
  require_order(M_min, std::min(M1, M2), "M_min", "the initial M1/M2");
  require_order(std::max(M1, M2), M_max, "the initial M1/M2", "M_max");
  require_order(B_min, std::min(B1, B2), "B_min", "the initial B1/B2");
  require_order(std::max(B1, B2), B_max, "the initial B1/B2", "B_max");
  require_order(K_min, std::min(K1, K2), "K_min", "the initial K1/K2");
  require_order(std::max(K1, K2), K_max, "the initial K1/K2", "K_max");
  require_order(burr_start, burr_end, "burr_start", "burr_end");
  require_order(gene_min, gene_max, "gene_min", "gene_max");
  require_order(dt, Tc, "dt", "Tc");
  require_order(W1 + W2, 100, "W1 + W2", "100");
  if (0.5 * dx > L) {
    throw InputError("setting L = " + format_number(L) + " leaves the line no cell of dx = " +
                     format_number(dx) + ": L must be at least dx/2");
  }
  if (x2_init >= L) {
    throw InputError("setting x2_init = " + format_number(x2_init) +
                     " must be below L = " + format_number(L) + " (the pass would be over)");
  }
  // Bounded so that a step count fits an int and one pass ends in seconds.
  const double steps_per_period = std::floor(Tc / dt + 0.5);
  if (steps_per_period > 1e6) {
    throw InputError("settings Tc = " + format_number(Tc) + " and dt = " + format_number(dt) +
                     " make " + format_number(steps_per_period) +
                     " physics steps per control period; at most 1e6 are allowed: raise dt");
  }
  if (steps_per_period * max_count > 1e8) {
    throw InputError("settings Tc, dt and max_count allow " +
                     format_number(steps_per_period * max_count) +
                     " physics steps in one pass; at most 1e8 are allowed: raise dt or lower "
                     "max_count");
  }
  double cells = (L + w) / dx;
  if (cells > 1e7) {
    throw InputError("settings L, w and dx make " + format_number(std::ceil(cells)) +
                     " surface cells; at most 1e7 are allowed: raise dx or shorten L");
  }
}

std::span<const SettingField> setting_fields() { return kFields; }

std::vector<const SettingField*> per_workpiece_fields() {
  std::vector<const SettingField*> fields;
  for (const SettingField& field : kFields) {
    if (field.per_workpiece) fields.push_back(&field);
  }
  return fields;
}

const SettingField* find_setting(std::string_view name) {
  for (const SettingField& field : kFields) {
    if (field.name == name) return &field;
  }
  return nullptr;
}

double setting_value(const Settings& settings, const SettingField& field) {
  return std::visit(
      [&]<class Member>(Member member) {
        if constexpr (std::is_same_v<Member, SettingChoice>) {
          return static_cast<double>(member.get(settings));
        } else {
          return static_cast<double>(settings.*member);
        }
      },
      field.member);
}

std::string setting_text(const Settings& settings, const SettingField& field) {
  const double value = setting_value(settings, field);
  if (field.is_choice()) return std::string(field.choices()[static_cast<std::size_t>(value)]);
  return format_number(value);
}

void apply_setting(Settings& settings, std::string_view name, std::string_view value) {
  const SettingField* field = find_setting(name);
  if (field == nullptr) {
    throw InputError("unknown setting '" + std::string(name) +
                     "': run 'deburr settings' for the list of names");
  }
  if (const auto* choice = std::get_if<SettingChoice>(&field->member)) {
    const auto names = choice->names();
    const auto found = std::find(names.begin(), names.end(), value);
    if (found == names.end()) {
      throw InputError("setting " + std::string(name) + " = '" + std::string(value) +
                       "' is not one of its choices: " + range_text(*field));
    }
    choice->set(settings, static_cast<std::size_t>(found - names.begin()));
    return;
  }
  std::optional<double> number = parse_finite(value);
  if (!number) {
    throw InputError("setting " + std::string(name) + ": '" + std::string(value) +
                     "' is not a finite number");
  }
  if (!in_range(*field, *number)) {
    throw InputError("setting " + std::string(name) + " = " + std::string(value) +
                     " is out of range: it must be in " + range_text(*field));
  }
  if (const auto* int_member = std::get_if<int Settings::*>(&field->member)) {
    if (*number != std::floor(*number)) {
      throw InputError("setting " + std::string(name) + " = " + std::string(value) +
                       " must be a whole number");
    }
    settings.*(*int_member) = static_cast<int>(*number);
  } else {
    settings.*std::get<double Settings::*>(field->member) = *number;
  }
}

void apply_assignment(Settings& settings, std::string_view assignment) {
  std::size_t equals = assignment.find('=');
  if (equals == std::string_view::npos || equals == 0) {
    throw InputError("'" + std::string(assignment) +
                     "' is not a setting: write it as name=value, e.g. kb=2e-4");
  }
  apply_setting(settings, assignment.substr(0, equals), assignment.substr(equals + 1));
}

}  // namespace deburr
