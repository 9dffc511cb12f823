// `eisp options`: the policy and planner options of the one registry, as the Markdown table of
// docs/formats.md (scenario keys under "planner", CLI flags, ranges, defaults).
#include <cstdio>

#include "commands/commands.h"
#include "eisp/planning/planner_options.h"

namespace eisp::cli {

void add_options_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("options", "list every policy and planner option (a Markdown table)");
  cmd->callback([] { std::fputs(options_markdown().c_str(), stdout); });
}

}  // namespace eisp::cli
