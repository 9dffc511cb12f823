// The shared tail of `eisp evaluate` and `eisp merge`: table on stdout, files, regret plot.
#include "commands/evaluation_output.h"

#include <iostream>

#include "eisp/render/plots.h"

namespace eisp::cli {

void report_evaluation(const Evaluation& ev, const std::string& out, const std::string& plot) {
  std::cout << markdown_table(ev);
  if (!out.empty()) {
    write_evaluation(out, ev);
    std::cerr << "results written to " << out << "/results.json, results.csv, table.md\n";
  }
  if (!plot.empty()) {
    const auto summary = summarise(ev);
    std::vector<render::RegretCase> cases;
    for (std::size_t i = 0; i < ev.cases.size(); ++i) {
      const auto& c = ev.cases[i];
      render::RegretCase rc;
      rc.label = std::to_string(c.grid.rows) + "x" + std::to_string(c.grid.cols) + " E" +
                 std::to_string(c.grid.energy) + " T" + std::to_string(c.grid.targets);
      if (c.paper) rc.paper = c.paper->regret;
      int present = 0;
      for (const auto& s : summary[i]) {
        rc.bars.push_back({"", s.regret, s.regret_std, s.regret_min, s.regret_max});
        present += s.scenarios;
      }
      if (present > 0) cases.push_back(std::move(rc));
    }
    render::write_regret_plot(plot, ev.policies, cases);
    std::cerr << "regret plot written to " << plot << "\n";
  }
}

}  // namespace eisp::cli
