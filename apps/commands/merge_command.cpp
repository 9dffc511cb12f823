// `eisp merge DIR...`: combines the results of `eisp evaluate --shard I/N --out DIR` runs into the
// table one run would have printed.
#include <iostream>
#include <memory>

#include "commands/commands.h"
#include "commands/evaluation_output.h"
#include "commands/output_paths.h"
#include "eisp/evaluation/evaluation.h"
#include "eisp/io/atomic_file.h"

namespace eisp::cli {

namespace {

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
  std::string plot;
};

}  // namespace

void add_merge_command(CLI::App& app) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand("merge", "combine `eisp evaluate --shard ... --out DIR` results into one table");
  cmd->add_option("dirs", args->dirs, "result directories of the shards")->required();
  cmd->add_option("--out", args->out, "write the merged results.json, results.csv and table.md here");
  cmd->add_option("--plot", args->plot, "draw the regret per case to this file (.png or .svg)");
  cmd->callback([args] {
    if (!args->out.empty()) check_output_dir(args->out, "--out");
    if (!args->plot.empty()) check_picture_path(args->plot, "--plot");
    const Evaluation ev = merge_evaluations(args->dirs);
    const std::size_t expected = ev.cases.size() * static_cast<std::size_t>(ev.scenarios);
    if (ev.rows.size() != expected)
      std::cerr << "eisp merge: warning: " << ev.rows.size() << " of " << expected
                << " scenarios present (a shard is missing); the table counts what is there\n";
    report_evaluation(ev, args->out, args->plot);
  });
}

}  // namespace eisp::cli
