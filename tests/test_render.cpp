// Tests of eisp_render: trace reading, the heat-map colours, the step pictures (PNG pixels, SVG
// cells), the summary sheet, the replay page (its policy, its SHA-256, names that are markup)
// and the result plots, on tests/data/trace_small.json and trace_pooled.json.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "eisp/input_error.h"
#include "eisp/render/colour_map.h"
#include "eisp/render/mission_figures.h"
#include "eisp/render/plots.h"
#include "eisp/render/replay_page.h"
#include "eisp/render/sha256.h"
#include "eisp/render/step_panel.h"
#include "eisp/render/trace.h"
#include "scratch_dir.h"

namespace fs = std::filesystem;
using namespace eisp::render;

namespace {

const std::string kTrace = std::string(EISP_TEST_DATA) + "/trace_small.json";
const std::string kPooledTrace = std::string(EISP_TEST_DATA) + "/trace_pooled.json";
// Names a scenario may hold (SPEC §5 allows printable Unicode, '<', '&' and quotes).
const std::string kImgName = "<img src=x onerror=\"document.body.dataset.pwned=1\">";
const std::string kScriptName = "<script>document.body.dataset.pwned=3</script>";

fs::path scratch_dir(const std::string& name) {
  return eisp::test::scratch_dir("eisp_test_render", name);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json fixture_json() {
  return nlohmann::json::parse(slurp(kTrace));
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// The fixture with Sedimentary and Fossil (a target, serviced at t = 2) renamed to markup.
Trace markup_trace() {
  std::string text = slurp(kTrace);
  text = replace_all(text, "\"Sedimentary\"", nlohmann::json(kImgName).dump());
  text = replace_all(text, "\"Fossil\"", nlohmann::json(kScriptName).dump());
  return parse_trace(nlohmann::json::parse(text));
}

std::string hex(const std::array<std::uint8_t, 32>& digest) {
  std::string out;
  char buf[3];
  for (auto b : digest) {
    std::snprintf(buf, sizeof buf, "%02x", b);
    out += buf;
  }
  return out;
}

// The text between the first `open` after `from` and the next `close`.
std::string between(const std::string& text, const std::string& open, const std::string& close, std::size_t from = 0) {
  const std::size_t a = text.find(open, from);
  if (a == std::string::npos) return "";
  const std::size_t b = text.find(close, a + open.size());
  return text.substr(a + open.size(), b - a - open.size());
}

// A decoded PNG, for reading pixels back.
struct Png {
  explicit Png(const fs::path& p) : surface(cairo_image_surface_create_from_png(p.c_str())) {}
  ~Png() { cairo_surface_destroy(surface); }
  bool ok() const { return cairo_surface_status(surface) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface); }
  int height() const { return cairo_image_surface_get_height(surface); }
  Rgb at(int x, int y) const {
    const unsigned char* row = cairo_image_surface_get_data(surface) + y * cairo_image_surface_get_stride(surface);
    const std::uint32_t px = reinterpret_cast<const std::uint32_t*>(row)[x];
    return {((px >> 16) & 0xff) / 255.0, ((px >> 8) & 0xff) / 255.0, (px & 0xff) / 255.0};
  }
  int count(Rgb c, double tol = 1.5 / 255) const {
    int n = 0;
    for (int y = 0; y < height(); ++y)
      for (int x = 0; x < width(); ++x) {
        const Rgb p = at(x, y);
        n += std::fabs(p.r - c.r) <= tol && std::fabs(p.g - c.g) <= tol && std::fabs(p.b - c.b) <= tol;
      }
    return n;
  }
  cairo_surface_t* surface;
};

void expect_colour(Rgb got, Rgb want) {
  EXPECT_NEAR(got.r, want.r, 2.0 / 255);
  EXPECT_NEAR(got.g, want.g, 2.0 / 255);
  EXPECT_NEAR(got.b, want.b, 2.0 / 255);
}

}  // namespace

TEST(RenderTrace, ReadsTheFixtureFieldByField) {
  const Trace t = read_trace(kTrace);
  EXPECT_EQ(t.rows, 4);
  EXPECT_EQ(t.cols, 4);
  EXPECT_EQ(t.D, 1);
  ASSERT_EQ(t.steps.size(), 4u);
  EXPECT_EQ(t.goal, (GridCell{2, 1}));
  EXPECT_TRUE(t.blocked({0, 2}));
  EXPECT_EQ(t.target_at({1, 1}), "Fossil");
  EXPECT_EQ(t.target_at({3, 3}), "Biomarker");
  EXPECT_FALSE(t.target_at({0, 0}).has_value());
  EXPECT_EQ(t.first_step_knowing({1, 1}), 2);  // level 1 from distance 1 at t = 1, level 0 at t = 2
  EXPECT_EQ(t.service_step({1, 1}), 2);
  EXPECT_EQ(t.first_step_knowing({3, 3}), -1);
  EXPECT_DOUBLE_EQ((*t.steps[0].rewards)[t.index({0, 1})], 4.8);
  EXPECT_TRUE(std::isnan((*t.steps[0].rewards)[t.index({0, 2})]));
  EXPECT_FALSE(t.steps[3].rewards.has_value());
  EXPECT_FALSE(t.steps[3].plan.has_value());
  ASSERT_TRUE(t.steps[0].plan.has_value());
  EXPECT_EQ(t.steps[0].plan->size(), 4u);
  ASSERT_TRUE(t.steps[2].serviced.has_value());
  EXPECT_EQ(t.steps[2].serviced->symbol, "Fossil");
  // Energies at the step's cell (SPEC §5): E = 7, E_kappa 3; 1 move, then 1 more and Fossil's 3.
  EXPECT_EQ(t.steps[1].energy_left, 6);
  EXPECT_EQ(t.steps[1].motion_energy_left, 3);
  EXPECT_EQ(t.steps[1].service_energy_left, 3);
  EXPECT_EQ(t.steps[2].energy_left, 2);
  EXPECT_EQ(t.steps[2].service_energy_left, 0);
  EXPECT_EQ(t.steps[0].decide_ms, 0.6);
  EXPECT_EQ(t.policy, "eisp");
}

TEST(RenderTrace, PooledPolicyTracesHaveOnlyTheEnergyLeft) {
  const Trace t = read_trace(kPooledTrace);
  EXPECT_EQ(t.policy, "eisp-adaptive");
  for (const auto& s : t.steps) {
    EXPECT_FALSE(s.motion_energy_left.has_value());
    EXPECT_FALSE(s.service_energy_left.has_value());
  }
  EXPECT_EQ(t.steps[2].energy_left, 2);
  EXPECT_EQ(energy_text(t.steps[2]), "energy left 2");
  EXPECT_EQ(energy_text(read_trace(kTrace).steps[1]), "energy left 6 (motion 3, service 3)");
  // A trace without a policy (written before SPEC §7) still reads.
  nlohmann::json j = fixture_json();
  j.erase("policy");
  EXPECT_FALSE(parse_trace(j).policy.has_value());
}

TEST(RenderTrace, MalformedTracesNameTheFieldAtFault) {
  auto error_of = [](const nlohmann::json& j) {
    try {
      parse_trace(j);
    } catch (const eisp::InputError& e) {
      return e.path();
    }
    return std::string("no error");
  };
  nlohmann::json j = fixture_json();
  j.erase("steps");
  EXPECT_EQ(error_of(j), "steps");
  j = fixture_json();
  j["steps"][1]["rewards"].erase(j["steps"][1]["rewards"].begin());
  EXPECT_EQ(error_of(j), "steps[1].rewards");
  j = fixture_json();
  j["steps"][2]["cell"] = {9, 0};
  EXPECT_EQ(error_of(j), "steps[2].cell");
  j = fixture_json();
  j["steps"][0]["knowledge"][0][2] = {{"symbol", "Flat"}, {"level", 1}};  // a blocked cell
  EXPECT_EQ(error_of(j), "steps[0].knowledge[0][2]");
  j = fixture_json();
  j["steps"][1].erase("energy_left");
  EXPECT_EQ(error_of(j), "steps[1].energy_left");
  j = fixture_json();
  j["steps"][0]["motion_energy_left"] = nullptr;  // service still a number
  EXPECT_EQ(error_of(j), "steps[0].service_energy_left");
  j = fixture_json();
  j["policy"] = {{"name", 3}};
  EXPECT_EQ(error_of(j), "policy.name");
  EXPECT_THROW(read_trace("/nonexistent/trace.json"), eisp::InputError);
  const fs::path bad = scratch_dir("bad") / "bad.json";
  std::ofstream(bad) << "{\"steps\": [";
  EXPECT_THROW(read_trace(bad.string()), eisp::InputError);
}

TEST(RenderColours, NegativeRewardsAreBlueGreyAndPositivesRunPaleToDarkRed) {
  const RewardColourScale scale(-1, 8);
  expect_colour(scale.colour(-1), RewardColourScale::negative_at_min());
  expect_colour(scale.colour(0), RewardColourScale::positive_stops().front().colour);
  expect_colour(scale.colour(8), RewardColourScale::positive_stops().back().colour);
  expect_colour(scale.colour(100), RewardColourScale::positive_stops().back().colour);
  // Visited cells (-1) are bluer than red; every positive reward is redder than blue.
  EXPECT_GT(scale.colour(-1).b, scale.colour(-1).r);
  for (double v : {0.1, 1.0, 4.8, 8.0}) EXPECT_GT(scale.colour(v).r, scale.colour(v).b) << v;
  // Darker for larger rewards (luminance decreases along the map).
  auto lum = [](Rgb c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; };
  EXPECT_GT(lum(scale.colour(1)), lum(scale.colour(4)));
  EXPECT_GT(lum(scale.colour(4)), lum(scale.colour(8)));
  const Trace t = read_trace(kTrace);
  EXPECT_DOUBLE_EQ(mission_colour_scale(t).vmin(), -1);
  EXPECT_DOUBLE_EQ(mission_colour_scale(t).vmax(), 8);  // Fossil's reward
}

TEST(RenderFigures, StepPngHasTheLayoutSizeAndHeatMapColoursAtKnownCells) {
  const Trace t = read_trace(kTrace);
  const fs::path png = scratch_dir("png") / "step.png";
  write_step_figure(t, 0, png.string());
  Png image(png);
  ASSERT_TRUE(image.ok());
  const FigureGeometry g = step_figure_geometry(t);
  EXPECT_EQ(image.width(), static_cast<int>(g.width));
  EXPECT_EQ(image.height(), static_cast<int>(g.height));
  EXPECT_GE(g.cell, 40);
  const RewardColourScale scale = mission_colour_scale(t);
  // A point near a cell's left edge, below its value: clear of text, outlines and arrows.
  auto sample = [&](GridCell c) {
    return image.at(static_cast<int>(g.grid_x + c.col * g.cell + 0.14 * g.cell),
                    static_cast<int>(g.grid_y + c.row * g.cell + 0.72 * g.cell));
  };
  expect_colour(sample({0, 0}), scale.colour(-1));     // the start, visited
  expect_colour(sample({0, 1}), scale.colour(4.8));    // Sedimentary seen from distance 1
  expect_colour(sample({3, 0}), scale.colour(0.875));  // unobserved
  expect_colour(sample({1, 0}), scale.colour(0.1));    // Flat: r_eps
}

TEST(RenderFigures, GoalStepShowsTheCellsVisited) {
  const Trace t = read_trace(kTrace);
  const fs::path png = scratch_dir("goal") / "goal.png";
  write_step_figure(t, 3, png.string());
  Png image(png);
  ASSERT_TRUE(image.ok());
  const FigureGeometry g = step_figure_geometry(t);
  const int x = static_cast<int>(g.grid_x + 1 * g.cell + 0.14 * g.cell);
  const int y = static_cast<int>(g.grid_y + 0 * g.cell + 0.72 * g.cell);
  expect_colour(image.at(x, y), {0.93, 0.93, 0.93});  // [0,1] never visited
  expect_colour(image.at(x, static_cast<int>(y + g.cell)), RewardColourScale::negative_at_min());
}

TEST(RenderFigures, StepSvgDrawsOneCellSizedRectanglePerCellWithItsRewardColour) {
  const Trace t = read_trace(kTrace);
  const fs::path svg = scratch_dir("svg") / "step.svg";
  write_step_figure(t, 1, svg.string());
  const std::string text = slurp(svg);
  const FigureGeometry g = step_figure_geometry(t);
  EXPECT_NE(text.find("width=\"" + std::to_string(static_cast<int>(g.width)) + "px\""), std::string::npos);
  // Cairo writes a filled rectangle as a closed 4-point path; find those of a cell's size.
  const std::regex rect(
      R"re(fill:rgb\(([0-9.]+)%,([0-9.]+)%,([0-9.]+)%\);[^"]*" d="M ([0-9.]+) ([0-9.]+) L ([0-9.]+) ([0-9.]+) L ([0-9.]+) ([0-9.]+) L ([0-9.]+) ([0-9.]+) Z)re");
  const RewardColourScale scale = mission_colour_scale(t);
  int cells = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), rect); it != std::sregex_iterator(); ++it) {
    const auto& m = *it;
    const double x0 = std::stod(m[4]), y0 = std::stod(m[5]), x1 = std::stod(m[6]), y2 = std::stod(m[9]);
    if (std::fabs(x1 - x0 - g.cell) > 1e-6 || std::fabs(y2 - y0 - g.cell) > 1e-6) continue;
    const int col = static_cast<int>(std::lround((x0 - g.grid_x) / g.cell));
    const int row = static_cast<int>(std::lround((y0 - g.grid_y) / g.cell));
    ASSERT_TRUE(row >= 0 && row < 4 && col >= 0 && col < 4) << m[0];
    ++cells;
    if (t.blocked({row, col})) continue;
    const Rgb want = scale.colour((*t.steps[1].rewards)[t.index({row, col})]);
    EXPECT_NEAR(std::stod(m[1]) / 100, want.r, 1e-3) << row << "," << col;
    EXPECT_NEAR(std::stod(m[2]) / 100, want.g, 1e-3) << row << "," << col;
    EXPECT_NEAR(std::stod(m[3]) / 100, want.b, 1e-3) << row << "," << col;
  }
  EXPECT_EQ(cells, 16);
}

TEST(RenderFigures, MissionFiguresWriteEveryStepAndASummary) {
  const Trace t = read_trace(kTrace);
  const fs::path dir = scratch_dir("all") / "fig";
  const auto written = write_mission_figures(t, dir.string(), {});
  ASSERT_EQ(written.size(), 10u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(fs::exists(dir / ("step_00" + std::to_string(k) + ".png")));
    EXPECT_TRUE(fs::exists(dir / ("step_00" + std::to_string(k) + ".svg")));
  }
  Png summary(dir / "summary.png");
  ASSERT_TRUE(summary.ok());
  // Four panels side by side are wider than four grids.
  EXPECT_GT(summary.width(), 4 * 4 * 72);
  for (const auto& p : fs::directory_iterator(dir))
    EXPECT_EQ(p.path().string().find(".tmp."), std::string::npos) << "left a temporary file";
}

TEST(RenderFigures, SummaryStepsDefaultToAnEvenSpreadAndRejectUnknownSteps) {
  EXPECT_EQ(default_summary_steps(4), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(default_summary_steps(12), (std::vector<int>{0, 2, 4, 7, 9, 11}));
  EXPECT_EQ(default_summary_steps(1), (std::vector<int>{0}));
  const Trace t = read_trace(kTrace);
  FigureOptions options;
  options.summary_steps = {0, 7};
  EXPECT_THROW(write_mission_figures(t, scratch_dir("reject").string(), options), eisp::InputError);
  EXPECT_THROW(write_step_figure(t, 0, (scratch_dir("ext") / "a.jpg").string()), eisp::InputError);
}

TEST(RenderReplay, PageIsSelfContainedAndEmbedsEveryStepAndCell) {
  const Trace t = read_trace(kTrace);
  const std::string page = build_replay_page(t);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_EQ(page.find("src="), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
  EXPECT_EQ(page.find("@import"), std::string::npos);
  const std::string open = "<script type=\"application/json\" id=\"eisp-data\">";
  const std::size_t a = page.find(open);
  ASSERT_NE(a, std::string::npos);
  const std::size_t b = page.find("</script>", a);
  const auto data = nlohmann::json::parse(page.substr(a + open.size(), b - a - open.size()));
  EXPECT_EQ(data["view"]["rows"].get<int>() * data["view"]["cols"].get<int>(), 16);
  EXPECT_EQ(data["trace"]["steps"].size(), 4u);
  EXPECT_EQ(data["view"]["goal"], nlohmann::json::array({2, 1}));
  EXPECT_EQ(data["view"]["targets"]["Fossil"]["mark"], "F");
  EXPECT_DOUBLE_EQ(data["view"]["colour"]["vmax"].get<double>(), 8);
}

TEST(RenderReplay, SymbolsCannotEndOrReopenTheDataBlock) {
  nlohmann::json j = fixture_json();
  j["environment"][3][0] = {"Flat", "</script><script>alert(1)</script>"};
  j["environment"][3][1] = {"Flat", "<!--<script>"};  // would swallow the next </script>
  const Trace trace = parse_trace(j);
  const std::string page = build_replay_page(trace);
  // The template has exactly two script elements; the symbols add no tag.
  std::size_t closes = 0;
  for (std::size_t at = page.find("</script>"); at != std::string::npos; at = page.find("</script>", at + 1)) ++closes;
  EXPECT_EQ(closes, 2u);
  const std::string data = between(page, "<script type=\"application/json\" id=\"eisp-data\">", "</script>");
  EXPECT_EQ(data.find('<'), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(data), replay_page_data(trace));
}

TEST(RenderReplay, Sha256AndBase64MatchTheirStandardsTestVectors) {
  // FIPS 180-4 examples (one block, two blocks) and the million-'a' vector; lengths 55, 64 and
  // 119 around the padding boundaries, from Python's hashlib.
  EXPECT_EQ(hex(sha256("")), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(hex(sha256("abc")), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(hex(sha256("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(hex(sha256(std::string(1000000, 'a'))), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  EXPECT_EQ(hex(sha256(std::string(55, 'a'))), "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
  EXPECT_EQ(hex(sha256(std::string(64, 'a'))), "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
  EXPECT_EQ(hex(sha256(std::string(119, 'a'))), "31eba51c313a5c08226adf18d4a359cfdfd8d2e816b13f4af952f7ea6584dcfb");
  // RFC 4648 section 10.
  const std::string in = "foobar";
  const char* want[] = {"", "Zg==", "Zm8=", "Zm9v", "Zm9vYg==", "Zm9vYmE=", "Zm9vYmFy"};
  for (std::size_t n = 0; n <= in.size(); ++n)
    EXPECT_EQ(base64(reinterpret_cast<const std::uint8_t*>(in.data()), n), want[n]) << n;
  EXPECT_EQ(csp_hash_source("abc"), "sha256-ungWv48Bz+pBQUDeXa4iI7ADYaOWF3qctBD/YfIAFa0=");
}

TEST(RenderReplay, PagePolicyAllowsOnlyItsOwnScriptAndStyleByHash) {
  const std::string page = build_replay_page(read_trace(kTrace));
  const std::string policy = replay_page_policy();
  // Before anything that could run or load.
  const std::size_t meta = page.find("<meta http-equiv=\"Content-Security-Policy\" content=\"" + policy + "\">");
  ASSERT_NE(meta, std::string::npos);
  EXPECT_LT(meta, page.find("<style>"));
  EXPECT_EQ(policy.rfind("default-src 'none'; ", 0), 0u);
  EXPECT_EQ(policy.find("unsafe"), std::string::npos);
  // The hashes are those of the page's one style sheet and one script, byte for byte.
  const std::string style = between(page, "<style>", "</style>");
  const std::string script = between(page, "<script>", "</script>");
  EXPECT_NE(policy.find("style-src '" + csp_hash_source(style) + "'"), std::string::npos);
  EXPECT_NE(policy.find("script-src '" + csp_hash_source(script) + "'"), std::string::npos);
  EXPECT_GT(script.size(), 1000u);
  // The script writes text, never markup (SPEC §5 names reach the page as data).
  for (const char* sink : {"innerHTML", "outerHTML", "insertAdjacentHTML", "document.write", "eval(", "Function(",
                           "setAttribute(\"on", "style="})
    EXPECT_EQ(script.find(sink), std::string::npos) << sink;
  EXPECT_EQ(page.find(" style="), std::string::npos);  // style attributes would need 'unsafe-inline'
}

TEST(RenderReplay, MarkupNamesStayDataInThePage) {
  const Trace trace = markup_trace();
  const std::string page = build_replay_page(trace);
  EXPECT_EQ(page.find(kImgName), std::string::npos);
  EXPECT_EQ(page.find(kScriptName), std::string::npos);
  EXPECT_EQ(page.find("<img"), std::string::npos);
  const auto data =
      nlohmann::json::parse(between(page, "<script type=\"application/json\" id=\"eisp-data\">", "</script>"));
  EXPECT_EQ(data["trace"]["steps"][2]["serviced"]["symbol"], kScriptName);
  EXPECT_TRUE(data["view"]["targets"].contains(kScriptName));
}

// Cairo draws text as glyph outlines: a name that is markup leaves no markup in the SVG.
TEST(RenderFigures, SvgOfMarkupNamesHoldsOnlyGlyphs) {
  const Trace trace = markup_trace();
  const fs::path dir = scratch_dir("markup");
  FigureOptions options;
  options.png = false;
  const auto written = write_mission_figures(trace, dir.string(), options);
  ASSERT_EQ(written.size(), 5u);
  for (const auto& path : written) {
    const std::string svg = slurp(path);
    ASSERT_EQ(svg.rfind("<?xml", 0), 0u) << path;
    for (const char* bad : {"<script", "<img", "onerror", "onload", "pwned", "<text", "<foreignObject", "href=\"http"})
      EXPECT_EQ(svg.find(bad), std::string::npos) << path << " holds " << bad;
    EXPECT_NE(svg.find("<use xlink:href=\"#glyph"), std::string::npos) << path;
  }
}

TEST(RenderFigures, TargetMarksEndOnWholeCharacters) {
  nlohmann::json j = fixture_json();
  j["targets"] = {{"\U0001F996 Dino", {{"reward", 8}, {"service_energy", 3}}}};
  EXPECT_EQ(target_mark(parse_trace(j), "\U0001F996 Dino"), "\U0001F996");
  j["targets"]["\U0001F996 Rex"] = {{"reward", 5}, {"service_energy", 1}};
  EXPECT_EQ(target_mark(parse_trace(j), "\U0001F996 Dino"), "\U0001F996 D");
  EXPECT_EQ(target_mark(parse_trace(j), "\U0001F996 Rex"), "\U0001F996 R");
}

TEST(RenderPlots, RegretBarsAreAsTallAsTheirMeans) {
  const fs::path png = scratch_dir("regret") / "regret.png";
  write_regret_plot(png.string(), {{"a", 1, 0, 1, 1}, {"b", 3, 0, 3, 3}});
  Png image(png);
  ASSERT_TRUE(image.ok());
  const Rgb bar{0.27, 0.51, 0.71};
  // Bar pixels in the left and right halves: same width, heights in the ratio of the means.
  int left = 0, right = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const Rgb p = image.at(x, y);
      if (std::fabs(p.r - bar.r) < 0.01 && std::fabs(p.g - bar.g) < 0.01 && std::fabs(p.b - bar.b) < 0.01)
        (x < image.width() / 2 ? left : right) += 1;
    }
  ASSERT_GT(left, 0);
  EXPECT_NEAR(static_cast<double>(right) / left, 3.0, 0.15);
  EXPECT_THROW(write_regret_plot(png.string(), {}), eisp::InputError);
}

TEST(RenderPlots, RuntimePlotDrawsEachBackendAndWritesSvg) {
  const fs::path dir = scratch_dir("runtime");
  const std::vector<RuntimeSeries> series = {{"bnb", {{4, 0.001}, {5, 0.004}, {6, 0.02}}},
                                             {"milp", {{4, 0.05}, {5, 0.3}, {6, 2.0}}}};
  write_runtime_plot((dir / "rt.png").string(), series);
  Png image(dir / "rt.png");
  ASSERT_TRUE(image.ok());
  EXPECT_GT(image.count({0.12, 0.47, 0.71}, 0.01), 50);  // first backend's colour
  EXPECT_GT(image.count({0.85, 0.37, 0.01}, 0.01), 50);  // second backend's colour
  write_runtime_plot((dir / "rt.svg").string(), series);
  EXPECT_EQ(slurp(dir / "rt.svg").rfind("<?xml", 0), 0u);
  EXPECT_THROW(write_runtime_plot((dir / "z.png").string(), {{"x", {{4, 0.0}}}}), eisp::InputError);
}
