// `eisp generate`: one random scenario of the regret evaluation (SPEC §4), written as a scenario
// file that `eisp run`, `eisp plan` and `eisp oracle` read.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands/commands.h"
#include "eisp/evaluation/scenario_generator.h"
#include "eisp/io/atomic_file.h"
#include "eisp/io/scenario_io.h"

namespace eisp::cli {

namespace {

struct GenerateArgs {
  GeneratorCase c;
  std::uint64_t seed = 1;
  std::string out;
};

}  // namespace

void add_generate_command(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "generate",
      "write a random scenario as in the paper's Table I: start [0,0], goal [rows-1,cols-2], the Mars refinement,\n"
      "per-type target counts Geometric(0.5) conditioned on --targets, locations from a seeded shuffle");
  cmd->add_option("--rows", args->c.rows, "grid rows")->required();
  cmd->add_option("--cols", args->c.cols, "grid columns")->required();
  cmd->add_option("--energy", args->c.energy, "energy budget E")->required();
  cmd->add_option("--targets", args->c.targets, "number of targets present (nu)")->required();
  cmd->add_option("--seed", args->seed, "scenario seed (evaluation rows list theirs)")->capture_default_str();
  cmd->add_option("--out,-o", args->out, "write the scenario to this file (default: stdout)");
  cmd->callback([args] {
    if (!args->out.empty()) check_output_file(args->out, "--out");
    const std::string text = scenario_to_json(generate_scenario(args->c, args->seed)).dump(2) + "\n";
    if (args->out.empty())
      std::cout << text;
    else
      write_file_atomic(args->out, text);
  });
}

}  // namespace eisp::cli
