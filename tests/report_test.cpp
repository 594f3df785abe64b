// The plan report opened in a real browser (headless Chromium, Debian's package): no
// console errors, the plots and the 3-D canvas are there and drawn, the time slider
// moves the robot; a failed plan's report still opens and shows what blocked.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace cellplan {
namespace {

namespace fs = std::filesystem;

using testing::read_file;

TEST(Report, PaperCellReportWorksInABrowser) {
  const std::string dir = testing::make_temp_dir();
  std::string out;
  ASSERT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " plan " + testing::source_path("cells/paper_pick_place.yaml") +
                                     " --out " + dir + " --quiet", &out), 0) << out;
  for (const char* f : {"report.html", "report_data.js", "three.min.js", "OrbitControls.js"}) {
    EXPECT_TRUE(fs::exists(fs::path(dir) / f)) << f;
  }
  // Self-contained: nothing fetched from the network.
  const std::string html = read_file(dir + "/report.html");
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));
  EXPECT_EQ(html.find("https://"), std::string::npos);
  Json r = testing::page_selftest(dir + "/report.html");
  ASSERT_TRUE(r.is_object()) << "the page did not run its self-test";
  EXPECT_EQ(r["errors"], Json::array()) << r;
  EXPECT_GE(r["plots"].get<double>(), 16);  // 4 plots × 4 joints
  EXPECT_EQ(r["axes"], true) << r;            // ticks on both axes of every plot
  EXPECT_EQ(r["legend_colours"], true) << r;  // each name in its curve's colour
  EXPECT_EQ(r["graph_labels"].get<double>(), 11) << r;                    // every point named under Γ_L
  EXPECT_EQ(r["graph_label_overlaps"].get<double>(), 0) << r;
  EXPECT_EQ(r["view"], true) << r;
  EXPECT_GT(r["canvas_nonblank"].get<double>(), 0.02) << r;  // robot and cell drawn
  EXPECT_GT(r["pose_change"].get<double>(), 1e-3) << r;     // the slider moves the robot
  EXPECT_EQ(r["verdict"], "DEPLOYABLE") << r;
  // The headline gain is over the fastest alternative timed, the second over the slowest:
  // the least and the largest gain of the candidates not chosen in plan.json.
  {
    const Json plan = testing::read_json(dir + "/plan.json");
    double least = 1e300, largest = -1e300;
    for (const auto& c : plan.at("candidates")) {
      if (c.at("chosen").get<bool>()) continue;
      least = std::min(least, c.at("gain").get<double>());
      largest = std::max(largest, c.at("gain").get<double>());
    }
    Json data = testing::read_json(dir + "/report_data.js");
    ASSERT_LT(least, 1e300) << "the paper's cell has an alternative timed";
    EXPECT_NEAR(data["figures"]["gain_over_best_alternative"].get<double>(), least, 1e-12);
    EXPECT_NEAR(data["figures"]["gain_over_slowest_alternative"].get<double>(), largest, 1e-12);
    EXPECT_GT(least, 0.0);
  }
  // A screenshot that is not blank.
  testing::run_command(testing::chromium(dir, "--window-size=1280,4200 --screenshot=" + dir + "/shot.png 'file://" + dir + "/report.html'") +
                           " 2>/dev/null", &out);
  ASSERT_TRUE(fs::exists(dir + "/shot.png"));
  EXPECT_GT(fs::file_size(dir + "/shot.png"), 100000u);
  fs::remove_all(dir);
}

TEST(Report, AFailedPlanStillShowsWhatBlocked) {
  const std::string dir = testing::make_temp_dir();
  std::string text = read_file(testing::source_path("cells/paper_pick_place.yaml"));
  auto rep = [&](const std::string& from, const std::string& to) { text.replace(text.find(from), from.size(), to); };
  rep("urdf: robots/paper_arm.urdf", "urdf: " + testing::source_path("cells/robots/paper_arm.urdf"));
  rep("mesh: ../meshes/tray.stl", "mesh: " + testing::source_path("meshes/tray.stl"));
  rep("mesh: ../meshes/obstacle.stl", "mesh: " + testing::source_path("meshes/obstacle.stl"));
  rep("{r: 0.28,  zeta: 0.40", "{r: 0.90,  zeta: 0.40");  // P6 out of reach
  std::ofstream(dir + "/far.yaml") << text;
  std::string out;
  EXPECT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " plan " + dir + "/far.yaml --out " + dir + "/out --quiet", &out), 1);
  Json r = testing::page_selftest(dir + "/out/report.html");
  ASSERT_TRUE(r.is_object());
  EXPECT_EQ(r["errors"], Json::array()) << r;
  EXPECT_EQ(r["verdict"], "NOT DEPLOYABLE") << r;
  std::string dom;
  testing::run_command(testing::chromium(dir + "/out", "--dump-dom 'file://" + dir + "/out/report.html'") + " 2>/dev/null", &dom);
  EXPECT_NE(dom.find("support point P6"), std::string::npos);
  EXPECT_NE(dom.find("outside the workspace"), std::string::npos);
  // One support-point record (support_point_summary) in check.json and the report, the
  // reachable and the unreachable alike; plan.json's record agrees on what both hold.
  const Json check = testing::read_json(dir + "/out/check.json"), data = testing::read_json(dir + "/out/report_data.js");
  const Json plan = testing::read_json(dir + "/out/plan.json");
  ASSERT_EQ(check.at("support_points").size(), data.at("support_points").size());
  bool unreachable_seen = false;
  for (std::size_t k = 0; k < check.at("support_points").size(); ++k) {
    Json c = check["support_points"][k], d = data["support_points"][k];
    EXPECT_EQ(c.at("inserted"), c.at("kind") == "inserted");
    c.erase("inserted");
    d.erase("feasible");
    EXPECT_EQ(c, d) << k;
    const Json& p = plan["support_points"][k];
    for (const char* key : {"label", "lambda", "kind", "position"}) EXPECT_EQ(c.at(key), p.at(key)) << k << " " << key;
    EXPECT_EQ(c.at("unreachable"), p.contains("unreachable") ? p.at("unreachable") : Json()) << k;
    unreachable_seen |= !c.at("reachable").get<bool>();
  }
  EXPECT_TRUE(unreachable_seen);
  fs::remove_all(dir);
}

TEST(Report, ALargeJobsReportIsBoundedAndStillWorks) {
  // The seam's first 150 points: ~100 configurations per point (free tool axis), about
  // 1.5 million edges in Γ_L. The report lists at most 4000 of them with per-stretch
  // counts, draws ≤ 16 arm sections per layer and ≤ ~1000 animation frames; its size
  // must not follow the edges (every edge was 135 MB for 50 points).
  const std::string dir = testing::make_temp_dir();
  std::string text = read_file(testing::source_path("cells/kr6_seam_900.yaml"));
  text.replace(text.find("urdf: robots/"), 13, "urdf: " + testing::source_path("cells/robots") + "/");
  std::size_t at = text.find("  points:\n");
  ASSERT_NE(at, std::string::npos);
  for (int i = 0; i <= 150; ++i) at = text.find('\n', at) + 1;
  text.resize(at);
  std::ofstream(dir + "/seam.yaml") << text;
  std::string out;
  ASSERT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " plan " + dir + "/seam.yaml --out " + dir + "/out", &out), 0)
      << out.substr(0, 2000);
  const std::string data = read_file(dir + "/out/report_data.js");
  Json report = testing::read_json(dir + "/out/report_data.js");
  const double total = report["graph"]["edges_total"].get<double>(), listed = report["graph"]["edges_listed"].get<double>();
  EXPECT_GT(total, 1e6);
  EXPECT_GT(listed, 0);
  EXPECT_LE(listed, 4000);
  EXPECT_LT(data.size(), 4u << 20) << "report_data.js is " << data.size() << " bytes";
  EXPECT_LT(std::count(out.begin(), out.end(), '\n'), 150 * 20) << "the console lists every configuration";
  EXPECT_NE(out.find("more (plan.json lists every configuration)"), std::string::npos);
  Json r = testing::page_selftest(dir + "/out/report.html");
  ASSERT_TRUE(r.is_object()) << "the page did not run its self-test";
  EXPECT_EQ(r["errors"], Json::array()) << r;
  EXPECT_EQ(r["view"], true) << r;
  EXPECT_GT(r["graph_labels"].get<double>(), 30) << r;  // 151 points: every n-th named, turned
  EXPECT_EQ(r["graph_label_overlaps"].get<double>(), 0) << r;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cellplan
