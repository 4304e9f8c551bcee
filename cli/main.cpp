// deburr: evolution-based virtual training of fuzzy rules for robotic deburring.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <optional>

#include "cli/commands.hpp"
#include "cli/help_format.hpp"
#include "core/input_error.hpp"
#include "service/cluster.hpp"
#include "service/evaluator_factory.hpp"

namespace {

// `text` with control characters (a CR, an escape sequence from a file
// name or a profile line) and the invisible byte order mark (U+FEFF, e.g.
// in the middle of a file) written as \xNN, so an error stays one clean
// line that shows what is wrong.
std::string printable(std::string_view text) {
  constexpr std::string_view kBom = "\xef\xbb\xbf";
  std::string out;
  auto escape = [&out](unsigned char byte) {
    constexpr char kHex[] = "0123456789abcdef";
    out += "\\x";
    out += kHex[byte >> 4];
    out += kHex[byte & 0xf];
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (text.substr(i).starts_with(kBom)) {
      for (char byte : kBom) escape(static_cast<unsigned char>(byte));
      i += kBom.size() - 1;
    } else if (c < 0x20 || c == 0x7f) {
      escape(c);
    } else {
      out += text[i];
    }
  }
  return out;
}

// Exit status `code`, unless standard output could not be written: a full
// disk or a closed file behind it must not pass for success.
int exit_status(int code) {
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "deburr: error: writing the output failed (is the disk full?)\n";
    return 2;
  }
  return code;
}

int run_command(int argc, char** argv, deburr::Cluster& cluster) {
  CLI::App app{
      "deburr: searches fuzzy rules that tune a robot's impedance controller while it deburrs a "
      "workpiece, scoring each rule set in a deterministic deburring simulator."};
  app.formatter(std::make_shared<deburr::cli::HelpFormatter>());
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("deburr ") + DEBURR_VERSION);
  int exit_code = 0;
  const deburr::EvaluatorFactory factory(&cluster);
  deburr::cli::add_simulate_command(app, exit_code);
  deburr::cli::add_train_command(app, factory, exit_code);
  deburr::cli::add_resume_command(app, factory, exit_code);
  deburr::cli::add_validate_command(app, exit_code);
  deburr::cli::add_query_commands(app, exit_code);
  deburr::cli::add_refine_commands(app, factory, exit_code);
  deburr::cli::add_evaluate_command(app, factory, exit_code);
  deburr::cli::add_explain_command(app, factory, exit_code);
  deburr::cli::add_rules_command(app, exit_code);
  deburr::cli::add_batch_commands(app, factory, exit_code);
  deburr::cli::add_serve_command(app, exit_code);
  deburr::cli::add_settings_command(app, exit_code);
  deburr::cli::add_workpieces_command(app, exit_code);
  try {
    cluster.check_ranks();
    std::vector<CLI::App*> commands = app.get_subcommands({});
    auto named = [&](CLI::App* sub) { return sub->get_name() == argv[1]; };
    if (argc > 1 && argv[1][0] != '-' && std::none_of(commands.begin(), commands.end(), named)) {
      std::string names;
      for (const CLI::App* sub : commands) names += " " + sub->get_name();
      throw deburr::InputError("unknown command '" + std::string(argv[1]) +
                               "'; the commands are:" + names);
    }
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return exit_status(app.exit(e));  // --help, --version
    std::string where = app.get_subcommands().empty()
                            ? std::string("deburr")
                            : "deburr " + app.get_subcommands().front()->get_name();
    std::cerr << where << ": error: " << printable(e.what()) << " (see '" << where << " --help')\n";
    return 2;
  } catch (const deburr::InputError& e) {
    std::cerr << "deburr: error: " << printable(e.what()) << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "deburr: internal error: " << printable(e.what()) << '\n';
    return 1;
  }
  return exit_status(exit_code);
}

}  // namespace

// Under mpirun or srun, every rank starts here: rank 0 runs the command, the
// other ranks serve its evaluations and print nothing.
int main(int argc, char** argv) {
  std::optional<deburr::Cluster> cluster;
  try {
    cluster.emplace(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "deburr: error: joining the MPI world failed: " << printable(e.what()) << '\n';
    return 1;
  }
  if (cluster->is_worker()) return cluster->serve();
  return cluster->finish(run_command(argc, argv, *cluster));
}
