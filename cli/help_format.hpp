// How deburr's --help reads: `deburr --help` lists each command on one line,
// and `deburr CMD --help` gives its whole description and options, every
// text wrapped to fit an 80-column terminal.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <string_view>

namespace deburr::cli {

// The width help is wrapped to.
inline constexpr std::size_t kHelpWidth = 80;

// `text` with its words wrapped into lines of at most `width` characters
// (a longer word keeps a line of its own); its line breaks are kept.
std::string wrapped(std::string_view text, std::size_t width);

// A command's one-line summary: its description up to the first line break,
// ". " or ": ", without a closing full stop.
std::string summary_of(std::string_view description);

// CLI11's help, with the command list one summary a line and descriptions
// wrapped. Set on the application before its commands are added, which
// take it over.
class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_description(const CLI::App* app) const override;
  std::string make_subcommand(const CLI::App* sub) const override;
  std::string make_option_desc(const CLI::Option* opt) const override;
  // Under the command list: where a command's detail is.
  std::string make_footer(const CLI::App* app) const override;
};

}  // namespace deburr::cli
