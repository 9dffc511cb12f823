// eisp: the command-line tool. Parses, dispatches to a subcommand, maps errors to exit codes:
// 0 success, 2 bad input or usage, 1 internal error.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>

#include "commands/commands.h"
#include "eisp/input_error.h"
#include "eisp/utf8_text.h"

int main(int argc, char** argv) {
  CLI::App app{
      "eisp: energy-constrained active exploration under incremental-resolution symbolic perception\n"
      "(Kamale, Haesaert, Vasile, CDC 2023). A robot with a fixed energy budget searches a grid for\n"
      "hidden targets, re-planning a maximum-reward path to its goal at every step."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "eisp " EISP_VERSION);
  eisp::cli::add_run_command(app);
  eisp::cli::add_plan_command(app);
  eisp::cli::add_bench_command(app);
  eisp::cli::add_oracle_command(app);
  eisp::cli::add_generate_command(app);
  eisp::cli::add_evaluate_command(app);
  eisp::cli::add_merge_command(app);
  eisp::cli::add_render_command(app);
  eisp::cli::add_replay_command(app);
  eisp::cli::add_options_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const eisp::InputError& e) {
    std::cerr << "eisp: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "eisp: internal error: " << eisp::utf8::escape_for_terminal(e.what()) << "\n";
    return 1;
  }
  return 0;
}
