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
    std::vector<render::RegretBar> bars;
    for (std::size_t i = 0; i < ev.cases.size(); ++i) {
      const auto& c = ev.cases[i];
      if (summary[i].scenarios == 0) continue;
      bars.push_back({std::to_string(c.grid.rows) + "x" + std::to_string(c.grid.cols) + " E" +
                          std::to_string(c.grid.energy) + " T" + std::to_string(c.grid.targets),
                      summary[i].regret, summary[i].regret_std, summary[i].regret_min, summary[i].regret_max});
    }
    render::write_regret_plot(plot, bars);
    std::cerr << "regret plot written to " << plot << "\n";
  }
}

}  // namespace eisp::cli
