// Strict text-to-number parsing shared by settings, profiles and gene files,
// and the splitting of the lists they and the options are written in.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace deburr {

// The finite double that `text` spells exactly, or nothing: "1e-3" and "+2"
// parse; "1e-3x", "", "nan", "inf" and " 2", "2\n" (a blank or any other
// character around the number) do not, as no whole-number option takes them.
std::optional<double> parse_finite(std::string_view text);

// The pieces of `text` between any two of the characters `separators`, in
// order, empty ones too: "a,,b" is "a", "", "b", and "" is one empty piece.
// Every list deburr reads is split here (a comma list such as --cases or
// --seeds by default); the caller decides what an empty piece means.
std::vector<std::string_view> split_list(std::string_view text, std::string_view separators = ",");

// Splits `text` at blanks and commas, dropping empty pieces.
std::vector<std::string_view> split_numbers(std::string_view text);

// Formats a double with the shortest text that reads back as the same value.
std::string format_number(double value);

// The range of a number a setting or a job key takes: [min, max], or
// (min, max] when it is open at min. The top is always inclusive.
struct NumberRange {
  double min = 0;
  double max = 0;
  bool min_exclusive = false;

  bool contains(double value) const;  // false for NaN and the infinities
  std::string text() const;           // "[0, 1024]", "(0, 1]"
};

}  // namespace deburr
