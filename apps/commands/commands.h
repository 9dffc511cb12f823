// The eisp subcommands: each file under commands/ adds one to the CLI11 app.
#pragma once

#include <CLI/CLI.hpp>

namespace eisp::cli {

void add_run_command(CLI::App& app);
void add_plan_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_oracle_command(CLI::App& app);
void add_generate_command(CLI::App& app);
void add_evaluate_command(CLI::App& app);
void add_merge_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_replay_command(CLI::App& app);
void add_options_command(CLI::App& app);

}  // namespace eisp::cli
