// Evaluation cases: the paper's Table I (SPEC §4), case files, and shard slices.
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "eisp/evaluation/evaluation.h"
#include "eisp/input_error.h"

namespace eisp {

using nlohmann::json;

std::vector<EvaluationCase> paper_cases() {
  // (grid, E, targets present) and the paper's F.I. / N.I.I. serviced and mean regret.
  return {
      {"1", {4, 4, 15, 3}, PaperRow{2.8, 1.5, 9.6}}, {"2", {5, 5, 17, 3}, PaperRow{2.2, 1.5, 5.4}},
      {"3", {5, 5, 20, 4}, PaperRow{2.8, 2.4, 3.2}}, {"4", {6, 6, 23, 4}, PaperRow{3.4, 2.4, 7.8}},
      {"5", {8, 8, 29, 6}, PaperRow{4.4, 3.8, 4.0}}, {"6", {8, 8, 18, 1}, PaperRow{1.0, 0.6, 3.2}},
      {"7", {8, 8, 20, 2}, PaperRow{1.7, 1.3, 2.8}},
  };
}

namespace {

void check_keys(const json& object, const std::string& path, std::initializer_list<const char*> allowed) {
  if (!object.is_object()) throw InputError(path, "must be an object");
  for (const auto& [key, value] : object.items()) {
    bool known = false;
    for (const char* a : allowed) known = known || key == a;
    if (!known) throw InputError(path.empty() ? key : path + "." + key, "unknown key");
  }
}

int integer(const json& object, const char* key, const std::string& path) {
  const std::string at = path + "." + key;
  if (!object.contains(key)) throw InputError(at, "is required");
  const json& v = object.at(key);
  if (!v.is_number_integer()) throw InputError(at, "must be an integer");
  return v.get<int>();
}

double number(const json& object, const char* key, const std::string& path) {
  const std::string at = path + "." + key;
  if (!object.contains(key)) throw InputError(at, "is required");
  if (!object.at(key).is_number()) throw InputError(at, "must be a number");
  return object.at(key).get<double>();
}

}  // namespace

std::vector<EvaluationCase> cases_from_json(const json& document) {
  check_keys(document, "", {"cases"});
  if (!document.contains("cases") || !document.at("cases").is_array() || document.at("cases").empty())
    throw InputError("cases", "must be a non-empty array");
  std::vector<EvaluationCase> cases;
  std::set<std::string> names;
  for (std::size_t i = 0; i < document.at("cases").size(); ++i) {
    const json& c = document.at("cases")[i];
    const std::string path = "cases." + std::to_string(i);
    check_keys(c, path, {"name", "rows", "cols", "energy", "targets", "paper"});
    EvaluationCase out;
    out.name = std::to_string(i + 1);
    if (c.contains("name")) {
      if (!c.at("name").is_string()) throw InputError(path + ".name", "must be a string");
      out.name = c.at("name").get<std::string>();
    }
    if (!names.insert(out.name).second) throw InputError(path + ".name", "\"" + out.name + "\" is used twice");
    out.grid = {integer(c, "rows", path), integer(c, "cols", path), integer(c, "energy", path),
                integer(c, "targets", path)};
    if (c.contains("paper")) {
      const json& p = c.at("paper");
      check_keys(p, path + ".paper", {"fi", "nii", "regret"});
      out.paper = PaperRow{number(p, "fi", path + ".paper"), number(p, "nii", path + ".paper"),
                           number(p, "regret", path + ".paper")};
    }
    // A case that cannot be generated is reported now, not after hours of the others.
    try {
      generate_scenario(out.grid, 1);
    } catch (const InputError& e) {
      throw InputError(path + "." + e.path(), std::string(e.what()).substr(e.path().size() + 2));
    }
    cases.push_back(std::move(out));
  }
  return cases;
}

std::vector<EvaluationCase> read_cases(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("", "cannot open case file " + path);
  json document;
  try {
    document = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError("", path + ": invalid JSON: " + e.what());
  }
  return cases_from_json(document);
}

json cases_to_json(const std::vector<EvaluationCase>& cases) {
  json list = json::array();
  for (const auto& c : cases) {
    json item = {{"name", c.name},
                 {"rows", c.grid.rows},
                 {"cols", c.grid.cols},
                 {"energy", c.grid.energy},
                 {"targets", c.grid.targets}};
    if (c.paper)
      item["paper"] = {{"fi", c.paper->fi_serviced}, {"nii", c.paper->nii_serviced}, {"regret", c.paper->regret}};
    list.push_back(item);
  }
  return {{"cases", list}};
}

Shard parse_shard(const std::string& text) {
  Shard shard;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> shard.index >> slash >> shard.count) || slash != '/' || !in.eof() || shard.count < 1 || shard.index < 1 ||
      shard.index > shard.count)
    throw InputError("--shard", "\"" + text + "\" is not I/N with 1 <= I <= N");
  return shard;
}

}  // namespace eisp
