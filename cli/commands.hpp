// The deburr subcommands. Each add_* registers one on the application; its
// callback stores the command's exit status in `exit_code`. Commands that
// evaluate get their evaluators from `factory`. Bad input is
// thrown as InputError and reported by main() with status 2.
#pragma once

#include <CLI/CLI.hpp>

#include "service/evaluator_factory.hpp"

namespace deburr::cli {

void add_simulate_command(CLI::App& app, int& exit_code);
void add_settings_command(CLI::App& app, int& exit_code);
void add_workpieces_command(CLI::App& app, int& exit_code);
void add_train_command(CLI::App& app, const EvaluatorFactory& factory, int& exit_code);
void add_resume_command(CLI::App& app, const EvaluatorFactory& factory, int& exit_code);
void add_validate_command(CLI::App& app, int& exit_code);
void add_query_commands(CLI::App& app, int& exit_code);  // runs, show, best, export
void add_refine_commands(CLI::App& app, const EvaluatorFactory& factory,
                         int& exit_code);  // refine, compare
void add_evaluate_command(CLI::App& app, const EvaluatorFactory& factory, int& exit_code);
void add_explain_command(CLI::App& app, const EvaluatorFactory& factory, int& exit_code);
void add_rules_command(CLI::App& app, int& exit_code);
void add_serve_command(CLI::App& app, int& exit_code);
void add_batch_commands(CLI::App& app, const EvaluatorFactory& factory,
                        int& exit_code);  // submit, worker, jobs, cancel

}  // namespace deburr::cli
