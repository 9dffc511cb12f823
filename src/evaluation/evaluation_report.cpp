// Aggregation of evaluation rows per case and the reports: the Markdown table in the layout of
// the paper's Table I (with the paper's numbers beside ours) and the per-scenario CSV.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string_view>

#include "eisp/evaluation/evaluation.h"
#include "eisp/planning/planner_options.h"
#include "eisp/utf8_text.h"

namespace eisp {

namespace {

std::string format(const char* pattern, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, v);
  return buffer;
}

// A CSV text field (RFC 4180: quoted when it holds a comma, a quote or a line break, quotes
// doubled). A text starting with = + - @ (or tab or CR) would run as a formula in a spreadsheet,
// so it gets a leading apostrophe; so does a text that starts with one, which makes the rule
// reversible: a reader drops one leading apostrophe of every text field that has one.
std::string csv_text(const std::string& text) {
  std::string field = text;
  if (!field.empty() && std::string_view("=+-@\t\r'").find(field.front()) != std::string_view::npos)
    field.insert(field.begin(), '\'');
  if (field.find_first_of(",\"\r\n") == std::string::npos) return field;
  std::string quoted = "\"";
  for (char ch : field) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

// A case name in a Markdown table cell printed to the terminal: control characters escaped
// (utf8::escape_for_terminal) and '|' escaped so the name stays in its cell.
std::string markdown_text(const std::string& text) {
  std::string out;
  for (char ch : utf8::escape_for_terminal(text)) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return out;
}

}  // namespace

std::string planner_description(const PlannerOptions& o) {
  std::ostringstream out;
  out.precision(12);
  out << o.backend << " lambda=" << o.lambda << " exploration_reward=" << o.exploration_reward;
  if (o.service_energy)
    out << " service_energy=" << *o.service_energy;
  else
    out << " geometric_p=" << o.geometric_p;
  out << " time_limit_s=" << o.time_limit_s << " node_limit=" << o.node_limit;
  // The registry's other options, where they differ from their defaults (the seed is the
  // scenario's own; the policies are listed apart; the thread count changes no proven plan).
  const PlannerOptions defaults;
  for (const NumericOption& option : numeric_options()) {
    const std::string_view key = option.key;
    if (key == "lambda" || key == "exploration_reward" || key == "geometric_p" || key == "time_limit_s" ||
        key == "node_limit" || key == "seed" || key == "threads")
      continue;
    if (o.*option.field != defaults.*option.field) out << ' ' << key << '=' << o.*option.field;
  }
  for (const ChoiceOption& option : choice_options())
    if (std::string_view(option.key) != "backend" && std::string_view(option.key) != "policy" &&
        o.*option.field != defaults.*option.field)
      out << ' ' << option.key << '=' << o.*option.field;
  return out.str();
}

std::vector<std::vector<CaseSummary>> summarise(const Evaluation& ev) {
  const std::size_t policies = ev.policies.size();
  std::vector<std::vector<CaseSummary>> out(ev.cases.size(), std::vector<CaseSummary>(policies));
  std::vector<std::vector<std::vector<double>>> regrets(ev.cases.size(), std::vector<std::vector<double>>(policies));
  for (const auto& row : ev.rows) {
    const auto p =
        static_cast<std::size_t>(std::find(ev.policies.begin(), ev.policies.end(), row.policy) - ev.policies.begin());
    if (p >= policies) continue;
    CaseSummary& c = out[static_cast<std::size_t>(row.case_index)][p];
    ++c.scenarios;
    c.fi_serviced += row.fi_serviced;
    c.serviced += row.serviced;
    c.fi_reward += row.fi_reward;
    c.reward += row.reward;
    c.unproven_steps += row.unproven_steps;
    regrets[static_cast<std::size_t>(row.case_index)][p].push_back(row.regret());
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t p = 0; p < policies; ++p) {
      CaseSummary& c = out[i][p];
      const auto& r = regrets[i][p];
      if (r.empty()) continue;
      const double n = static_cast<double>(r.size());
      c.fi_serviced /= n;
      c.serviced /= n;
      c.fi_reward /= n;
      c.reward /= n;
      double sum = 0;
      for (double v : r) sum += v;
      c.regret = sum / n;
      double squares = 0;
      for (double v : r) squares += (v - c.regret) * (v - c.regret);
      c.regret_std = r.size() > 1 ? std::sqrt(squares / (n - 1)) : 0.0;
      c.regret_min = *std::min_element(r.begin(), r.end());
      c.regret_max = *std::max_element(r.begin(), r.end());
    }
  return out;
}

std::string markdown_table(const Evaluation& ev) {
  const auto summary = summarise(ev);
  std::ostringstream out;
  out << "| Case | Grid | E | Targets present | Scenarios | Policy | F.I. serviced | Serviced | Mean regret | Regret "
         "std | Regret min | Regret max | Paper F.I. | Paper N.I.I. | Paper regret |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  int unproven = 0;
  for (std::size_t i = 0; i < ev.cases.size(); ++i) {
    const EvaluationCase& c = ev.cases[i];
    for (std::size_t p = 0; p < ev.policies.size(); ++p) {
      const CaseSummary& s = summary[i][p];
      unproven += s.unproven_steps;
      out << "| " << markdown_text(c.name) << " | " << c.grid.rows << " x " << c.grid.cols << " | " << c.grid.energy
          << " | " << c.grid.targets << " | " << s.scenarios << " | " << ev.policies[p] << " | ";
      if (s.scenarios == 0)
        out << "- | - | - | - | - | - | ";
      else
        out << format("%.1f", s.fi_serviced) << " | " << format("%.1f", s.serviced) << " | " << format("%.1f", s.regret)
            << " | " << format("%.1f", s.regret_std) << " | " << format("%g", s.regret_min) << " | "
            << format("%g", s.regret_max) << " | ";
      if (c.paper)
        out << format("%g", c.paper->fi_serviced) << " | " << format("%g", c.paper->nii_serviced) << " | "
            << format("%g", c.paper->regret) << " |\n";
      else
        out << "- | - | - |\n";
    }
  }
  if (unproven > 0)
    out << "\n"
        << unproven << " planning step(s) stopped at the time or node limit: those missions may differ between runs.\n";
  return out.str();
}

std::string rows_csv(const Evaluation& ev) {
  std::ostringstream out;
  out << "case,case_name,rows,cols,energy,targets,index,seed,policy,targets_present,fi_serviced,fi_reward,"
         "fi_energy_used,serviced,reward,energy_used,moves,reached_goal,simulated,service_energy,regret,"
         "unproven_steps\n";
  for (const auto& r : ev.rows) {
    const EvaluationCase& c = ev.cases[static_cast<std::size_t>(r.case_index)];
    out << r.case_index + 1 << "," << csv_text(c.name) << "," << c.grid.rows << "," << c.grid.cols << ","
        << c.grid.energy << "," << c.grid.targets << "," << r.index << "," << r.seed << "," << csv_text(r.policy) << ","
        << r.targets_present << "," << r.fi_serviced << "," << format("%.10g", r.fi_reward) << "," << r.fi_energy_used
        << "," << r.serviced << "," << format("%.10g", r.reward) << "," << r.energy_used << "," << r.moves << ","
        << (r.reached_goal ? "true" : "false") << "," << (r.simulated ? "true" : "false") << ","
        << (r.service_energy ? std::to_string(*r.service_energy) : std::string()) << "," << format("%.10g", r.regret())
        << "," << r.unproven_steps << "\n";
  }
  return out.str();
}

}  // namespace eisp
