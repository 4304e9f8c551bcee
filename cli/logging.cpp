#include "logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "core/input_error.hpp"

namespace deburr::cli {

void add_logging_options(CLI::App* cmd, std::string& level, bool& quiet) {
  cmd->add_option("--log-level", level, "Log level: trace, debug, info, warn, error, off")
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", quiet, "No progress line and no logs below warnings");
}

void configure_logging(const std::string& level, bool quiet) {
  auto logger = spdlog::stderr_color_mt("deburr");
  logger->set_pattern("%Y-%m-%d %H:%M:%S %^%l%$ %v");
  spdlog::set_default_logger(logger);
  spdlog::level::level_enum parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off") {
    throw InputError("--log-level '" + level +
                     "' is not a level: use trace, debug, info, warn, error or off");
  }
  spdlog::set_level(quiet ? spdlog::level::warn : parsed);
}

}  // namespace deburr::cli
