// `eisp replay TRACE -o mission.html`: a self-contained page replaying the mission step by step
// in a browser, opened from the file system (docs/visualisation.md).
#include <cstdio>
#include <memory>
#include <string>

#include "commands/commands.h"
#include "eisp/io/atomic_file.h"
#include "eisp/render/replay_page.h"
#include "eisp/render/trace.h"

namespace eisp::cli {
namespace {

struct ReplayArgs {
  std::string trace;
  std::string out;
};

void replay(const ReplayArgs& args) {
  check_output_file(args.out, "--output");
  const render::Trace trace = render::read_trace(args.trace);
  render::write_replay_page(trace, args.out);
  std::printf("wrote %s: %dx%d grid, %zu steps\n", args.out.c_str(), trace.rows, trace.cols, trace.steps.size());
}

}  // namespace

void add_replay_command(CLI::App& app) {
  auto args = std::make_shared<ReplayArgs>();
  CLI::App* cmd = app.add_subcommand("replay",
                                     "Write one self-contained HTML page that replays a mission trace (step slider, "
                                     "play/pause, heat map, plan, energies, serviced targets, cell details on hover)");
  cmd->add_option("trace", args->trace, "Mission trace JSON written by `eisp run --trace`")->required();
  cmd->add_option("-o,--output", args->out, "The HTML file to write")->required();
  cmd->callback([args] { replay(*args); });
}

}  // namespace eisp::cli
