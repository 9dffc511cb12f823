// `eisp render TRACE --out DIR`: one reward-evolution picture per mission step and a summary
// sheet, as PNG and SVG (docs/visualisation.md).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands/commands.h"
#include "eisp/io/atomic_file.h"
#include "eisp/render/mission_figures.h"
#include "eisp/render/trace.h"

namespace eisp::cli {
namespace {

struct RenderArgs {
  std::string trace;
  std::string out;
  std::string format = "both";
  std::vector<int> steps;
};

void render(const RenderArgs& args) {
  check_output_dir(args.out, "--out");
  const render::Trace trace = render::read_trace(args.trace);
  render::FigureOptions options;
  options.png = args.format != "svg";
  options.svg = args.format != "png";
  options.summary_steps = args.steps;
  const std::vector<std::string> written = render::write_mission_figures(trace, args.out, options);
  std::printf("wrote %zu files to %s: %zu steps and a summary sheet\n", written.size(), args.out.c_str(),
              trace.steps.size());
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render",
                                     "Draw every step of a mission trace (rewards as a heat map, plan, sensing range, "
                                     "targets, goal) and a summary sheet, as PNG and SVG");
  cmd->add_option("trace", args->trace, "Mission trace JSON written by `eisp run --trace`")->required();
  cmd->add_option("--out,-o", args->out, "Directory for step_NNN.png/.svg and summary.png/.svg")->required();
  cmd->add_option("--format", args->format, "Picture format")
      ->check(CLI::IsMember({"png", "svg", "both"}))
      ->capture_default_str();
  cmd->add_option("--steps", args->steps,
                  "Values of t shown side by side on the summary sheet (default: up to 6, evenly "
                  "spread from the first to the last step)")
      ->delimiter(',');
  cmd->callback([args] { render(*args); });
}

}  // namespace eisp::cli
