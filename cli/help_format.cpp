#include "help_format.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace deburr::cli {

namespace {

// One paragraph (no line break) wrapped into lines of at most `width`.
std::string wrapped_paragraph(std::string_view text, std::size_t width) {
  std::string out, line;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t space = std::min(text.find(' ', start), text.size());
    const std::string_view word = text.substr(start, space - start);
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += line + '\n';
      line.clear();
    }
    if (!word.empty()) {
      if (!line.empty()) line += ' ';
      line += word;
    }
    start = space + 1;
  }
  return out + line;
}

}  // namespace

std::string wrapped(std::string_view text, std::size_t width) {
  std::string out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    out += wrapped_paragraph(text.substr(start, end - start), width);
    if (end < text.size()) out += '\n';
    start = end + 1;
  }
  return out;
}

std::string summary_of(std::string_view description) {
  std::size_t end = description.find('\n');
  for (std::string_view stop : {". ", ": "}) end = std::min(end, description.find(stop));
  std::string_view summary = description.substr(0, end);
  if (summary.ends_with('.')) summary.remove_suffix(1);
  return std::string(summary);
}

std::string HelpFormatter::make_description(const CLI::App* app) const {
  const std::string description = CLI::Formatter::make_description(app);
  return description.empty() ? description : wrapped(description, kHelpWidth) + '\n';
}

std::string HelpFormatter::make_subcommand(const CLI::App* sub) const {
  std::size_t name_width = 0;
  for (const CLI::App* command : sub->get_parent()->get_subcommands({}))
    name_width = std::max(name_width, command->get_name().size());
  return fmt::format("  {:<{}}  {}\n", sub->get_display_name(), name_width,
                     summary_of(sub->get_description()));
}

std::string HelpFormatter::make_option_desc(const CLI::Option* opt) const {
  return wrapped(opt->get_description(), kHelpWidth - get_column_width());
}

std::string HelpFormatter::make_footer(const CLI::App* app) const {
  if (app->get_parent() != nullptr) return CLI::Formatter::make_footer(app);
  return "Run 'deburr COMMAND --help' for a command's options and what it does in detail.\n";
}

}  // namespace deburr::cli
