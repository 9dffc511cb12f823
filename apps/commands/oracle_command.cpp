// `eisp oracle SCENARIO [--json]`: the full-information plan F.I. (SPEC §3.6) of a scenario's
// realised environment: path, serviced targets, service reward and energy used.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands/commands.h"
#include "eisp/evaluation/oracle.h"
#include "eisp/io/scenario_io.h"
#include "eisp/model/environment.h"
#include "eisp/utf8_text.h"

namespace eisp::cli {

namespace {

struct OracleArgs {
  std::string scenario;
  bool json = false;
};

void print_text(const Scenario& s, const OracleResult& r) {
  auto text = [&](CellId x) {
    return "[" + std::to_string(x / s.grid.cols()) + "," + std::to_string(x % s.grid.cols()) + "]";
  };
  std::string path;
  for (const CellId x : r.path) path += (path.empty() ? "" : " ") + text(x);
  std::printf("F.I. plan (exact, full information): %zu of %d targets serviced, service reward %g\n", r.serviced.size(),
              r.targets_present, r.reward);
  std::printf("energy used: %d of %d (motion %d, service %d)\n", r.energy_used(), s.energy, r.motion_energy,
              r.service_energy);
  for (const auto& sv : r.serviced) {
    const Target& t = s.targets[static_cast<std::size_t>(sv.target)];
    std::printf("  service %s at %s (step %d): reward %g, energy %d\n", utf8::escape_for_terminal(t.symbol).c_str(),
                text(sv.cell).c_str(), sv.step, t.reward, t.service_energy);
  }
  std::printf("path (%zu moves): %s\n", r.path.size() - 1, path.c_str());
}

}  // namespace

void add_oracle_command(CLI::App& app) {
  auto args = std::make_shared<OracleArgs>();
  CLI::App* cmd = app.add_subcommand(
      "oracle", "the full-information baseline F.I.: the best plan knowing every cell's ground truth");
  cmd->add_option("scenario", args->scenario, "scenario file (JSON, see docs/formats.md)")->required();
  cmd->add_flag("--json", args->json, "print the plan as JSON");
  cmd->callback([args] {
    const Scenario s = read_scenario(args->scenario);
    const OracleResult r = solve_full_information(s, Environment::realise(s));
    if (args->json)
      std::cout << oracle_to_json(s, r).dump(2) << "\n";
    else
      print_text(s, r);
  });
}

}  // namespace eisp::cli
