#include "evaluation_result.hpp"

#include <array>

namespace deburr {

namespace {
constexpr std::array<std::string_view, 4> kNames = {"none", "too_slow", "force_limit", "unstable"};
}

std::string_view fail_reason_name(FailReason reason) { return kNames[static_cast<int>(reason)]; }

std::optional<FailReason> parse_fail_reason(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<FailReason>(i);
  }
  return std::nullopt;
}

}  // namespace deburr
