// Names of enums: each enum that is written as text (in job files, stored
// rows, JSON, --help) has ONE table of its values and their names, declared
// beside it as
//
//   constexpr std::array<EnumName<Backend>, 3> enum_names(Backend) {
//     return {{{Backend::automatic, "auto"}, {Backend::threads, "threads"}, ...}};
//   }
//
// and found by argument-dependent lookup. That table gives the name of a
// value (enum_name), the value of a name (parse_enum) and the list of names
// (enum_name_list), so a new value is one row.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/input_error.hpp"

namespace deburr {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

// An enum with a name table.
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires {
  enum_names(E{});
};

// The name of `value`; "?" for a value the table lacks (a cast integer).
template <NamedEnum E>
constexpr std::string_view enum_name(E value) {
  for (const EnumName<E>& entry : enum_names(E{})) {
    if (entry.value == value) return entry.name;
  }
  return "?";
}

// The value called `name`, or nothing.
template <NamedEnum E>
constexpr std::optional<E> parse_enum(std::string_view name) {
  for (const EnumName<E>& entry : enum_names(E{})) {
    if (entry.name == name) return entry.value;
  }
  return std::nullopt;
}

// Every name, in table order.
template <NamedEnum E>
std::vector<std::string_view> enum_name_list() {
  std::vector<std::string_view> names;
  for (const EnumName<E>& entry : enum_names(E{})) names.push_back(entry.name);
  return names;
}

// The position of `value` in its table (its index as a choice), or the
// table's size for a value it lacks.
template <NamedEnum E>
constexpr std::size_t enum_index(E value) {
  std::size_t index = 0;
  for (const EnumName<E>& entry : enum_names(E{})) {
    if (entry.value == value) break;
    ++index;
  }
  return index;
}

// A field of a struct `Owner` that holds a named enum (a choice), read and
// set by the index of its value in the enum's table, so that one table of
// fields can hold choices of any enum.
template <class Owner>
struct ChoiceMember {
  std::vector<std::string_view> (*names)();
  std::size_t (*get)(const Owner&);
  void (*set)(Owner&, std::size_t);
};

namespace detail {
template <class T, class C>
C owner_of_member(T C::*);
}  // namespace detail

// The ChoiceMember of the enum field `Member`, e.g. &Settings::objective.
template <auto Member>
auto choice_member() {
  using Owner = decltype(detail::owner_of_member(Member));
  using Choice = std::remove_cvref_t<decltype(std::declval<Owner&>().*Member)>;
  return ChoiceMember<Owner>{
      &enum_name_list<Choice>, [](const Owner& owner) { return enum_index(owner.*Member); },
      [](Owner& owner, std::size_t index) { owner.*Member = enum_names(Choice{})[index].value; }};
}

// The names quoted, as an error lists the ones it takes: "es" or "cmaes";
// "auto", "threads" or "mpi".
std::string quoted_alternatives(const std::vector<std::string_view>& names);

// "<what> '<value>' is not known; <what> must be "a" or "b"": the one wording
// for a name that a choice of `names` does not have.
std::string unknown_name(std::string_view what, std::string_view value,
                         const std::vector<std::string_view>& names);

// The value called `name`; InputError with unknown_name()'s wording for a
// name E does not have.
template <NamedEnum E>
E parse_choice(std::string_view what, std::string_view name) {
  if (const std::optional<E> value = parse_enum<E>(name)) return *value;
  throw InputError(unknown_name(what, name, enum_name_list<E>()));
}

}  // namespace deburr
