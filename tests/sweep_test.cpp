// Layout sweeps: the sampling, the sweep file and its errors, the variants, and whole
// sweeps through the CLI — the same table with 1 and 2 threads, resumed after a crash,
// and on a single-node Slurm cluster started by the test itself.
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "cellplan/cell_loader.h"
#include "cellplan/error.h"
#include "cellplan/sweep.h"
#include "test_support.h"

namespace cellplan {
namespace {

namespace fs = std::filesystem;
using testing::run_command;
using testing::source_path;

std::string write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

/// A sweep file over the shipped paper cell (absolute path), with the given body.
std::string sweep_file(const std::string& dir, const std::string& body, const std::string& name = "sweep.yaml") {
  return write(dir, name, "cellplan_sweep: 1\ncell: " + source_path("cells/paper_pick_place.yaml") + "\n" + body);
}

/// The table without its wall-clock columns (names ending in _ms).
std::vector<std::vector<std::string>> table_without_times(const std::string& csv) {
  const testing::CsvTable t = testing::read_csv(csv);
  std::vector<std::vector<std::string>> out;
  std::vector<std::string> header;
  std::vector<bool> keep;
  for (const std::string& h : t.header) {
    keep.push_back(h.size() < 3 || h.compare(h.size() - 3, 3, "_ms") != 0);
    if (keep.back()) header.push_back(h);
  }
  out.push_back(header);
  for (const auto& r : t.rows) {
    std::vector<std::string> row;
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (keep[i]) row.push_back(r[i]);
    }
    out.push_back(row);
  }
  return out;
}

std::string cellplan(const std::string& args) { return std::string(CELLPLAN_BINARY) + " " + args; }

// ---- sampling ---------------------------------------------------------------------------

TEST(SweepSampling, SobolPointsFormANet) {
  // The first 2^m points of the first two dimensions: every box [a/2^i, (a+1)/2^i) x
  // [b/2^j, (b+1)/2^j) with i + j = m holds exactly one (Sobol's (0, m, 2)-net), and in
  // each of the 16 dimensions every interval of length 2^-m holds one. The seed's
  // digital shift keeps both.
  for (std::uint64_t seed : {1ull, 99ull}) {
    constexpr int m = 7, n = 1 << m;
    const auto p = sobol_points(n, kMaxSobolDimensions, seed);
    for (int i = 0; i <= m; ++i) {
      const int j = m - i;
      std::set<std::pair<int, int>> boxes;
      for (const auto& x : p) boxes.insert({static_cast<int>(x[0] * (1 << i)), static_cast<int>(x[1] * (1 << j))});
      EXPECT_EQ(boxes.size(), static_cast<std::size_t>(n)) << "i = " << i << ", seed " << seed;
    }
    for (int d = 0; d < kMaxSobolDimensions; ++d) {
      std::set<int> cells;
      for (const auto& x : p) {
        ASSERT_GE(x[static_cast<std::size_t>(d)], 0.0);
        ASSERT_LT(x[static_cast<std::size_t>(d)], 1.0);
        cells.insert(static_cast<int>(x[static_cast<std::size_t>(d)] * n));
      }
      EXPECT_EQ(cells.size(), static_cast<std::size_t>(n)) << "dimension " << d;
    }
  }
  // Unshifted (x_n XOR x_0), the second dimension is Sobol's: 1/2, 3/4, 1/4, 5/8 for n = 1..4.
  const auto p = sobol_points(5, 2, 3);
  auto bits = [](double x) { return static_cast<std::uint32_t>(x * 4294967296.0); };
  const double expect[] = {0.5, 0.75, 0.25, 0.625};
  for (int k = 1; k <= 4; ++k) EXPECT_EQ((bits(p[static_cast<std::size_t>(k)][1]) ^ bits(p[0][1])) * 0x1.0p-32, expect[k - 1]);
  EXPECT_NE(sobol_points(8, 3, 1), sobol_points(8, 3, 2));
  EXPECT_EQ(sobol_points(8, 3, 1), sobol_points(8, 3, 1));
}

TEST(SweepSampling, LatinHypercubeHasOneSamplePerStratum) {
  constexpr int n = 37;
  const auto p = latin_hypercube(n, 5, 11);
  for (int d = 0; d < 5; ++d) {
    std::set<int> strata;
    for (const auto& x : p) strata.insert(static_cast<int>(x[static_cast<std::size_t>(d)] * n));
    EXPECT_EQ(strata.size(), static_cast<std::size_t>(n));
  }
  EXPECT_EQ(latin_hypercube(n, 5, 11), p);
  EXPECT_NE(latin_hypercube(n, 5, 12), p);
}

// ---- sweep files and variants -------------------------------------------------------

TEST(SweepFile, AGridIsTheProductWithTheLastParameterFastest) {
  const std::string dir = testing::make_temp_dir();
  const SweepSpec spec = load_sweep(sweep_file(dir,
      "parameters:\n"
      "  - {name: a, path: 'objects[obstacle].pose.xyz[0]', values: [-0.05, 0.05]}\n"
      "  - {name: b, path: 'objects[obstacle].pose.xyz[1]', range: [0.36, 0.48], steps: 5}\n"));
  ASSERT_EQ(variant_count(spec), 10);
  const auto v = sweep_variants(spec);
  ASSERT_EQ(v.size(), 10u);
  EXPECT_EQ(v[0], (std::vector<double>{-0.05, 0.36}));
  EXPECT_EQ(v[1], (std::vector<double>{-0.05, 0.39}));
  EXPECT_EQ(v[3], (std::vector<double>{-0.05, 0.45}));  // the decimal the user means
  EXPECT_EQ(v[9], (std::vector<double>{0.05, 0.48}));
  EXPECT_EQ(spec.parameters[1].lo, 0.36);
  EXPECT_EQ(spec.parameters[1].hi, 0.48);
}

TEST(SweepFile, SetOffsetAndScaleChangeOnlyTheNamedNumbers) {
  const std::string dir = testing::make_temp_dir();
  const SweepSpec spec = load_sweep(sweep_file(dir,
      "parameters:\n"
      "  - {name: x, path: 'objects[obstacle].pose.xyz[0]', values: [0.125]}\n"
      "  - {name: dz, paths: ['objects[tray].pose.xyz[2]', 'task.points[0].zeta'], mode: offset, values: [0.5]}\n"
      "  - {name: v, path: planner.velocity_limits, mode: scale, values: [2]}\n"));
  const YAML::Node base = YAML::Load(spec.cell_text);
  const YAML::Node cell = YAML::Load(variant_cell_text(spec, sweep_variants(spec)[0]));
  EXPECT_EQ(cell["objects"][1]["pose"]["xyz"][0].as<double>(), 0.125);
  EXPECT_EQ(cell["objects"][1]["pose"]["xyz"][1].as<double>(), base["objects"][1]["pose"]["xyz"][1].as<double>());
  EXPECT_EQ(cell["objects"][0]["pose"]["xyz"][2].as<double>(), base["objects"][0]["pose"]["xyz"][2].as<double>() + 0.5);
  EXPECT_EQ(cell["task"]["points"][0]["zeta"].as<double>(), base["task"]["points"][0]["zeta"].as<double>() + 0.5);
  EXPECT_EQ(cell["task"]["points"][1]["zeta"].as<double>(), base["task"]["points"][1]["zeta"].as<double>());
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(cell["planner"]["velocity_limits"][k].as<double>(), 2.0);
  // File names become absolute, so the variant loads from anywhere.
  EXPECT_TRUE(fs::path(cell["robot"]["urdf"].as<std::string>()).is_absolute());
  EXPECT_TRUE(fs::exists(cell["objects"][0]["mesh"].as<std::string>()));
}

TEST(SweepFile, EveryShippedSweepLoadsAndItsVariantsAreCells) {
  int sweeps = 0;
  for (const auto& e : fs::directory_iterator(source_path("cells/sweeps"))) {
    if (e.path().extension() != ".yaml") continue;
    ++sweeps;
    const SweepSpec spec = load_sweep(e.path().string());
    const auto variants = sweep_variants(spec);
    ASSERT_EQ(static_cast<long long>(variants.size()), variant_count(spec)) << e.path();
    for (std::size_t v = 0; v < variants.size(); ++v) {
      for (std::size_t d = 0; d < spec.parameters.size(); ++d) {  // inside the stated range
        EXPECT_GE(variants[v][d], spec.parameters[d].lo) << e.path();
        EXPECT_LE(variants[v][d], spec.parameters[d].hi) << e.path();
      }
    }
    EXPECT_NO_THROW(load_cell_text(spec.cell_file, variant_cell_text(spec, variants.front()))) << e.path();
  }
  EXPECT_GE(sweeps, 3);
}

/// load_sweep's error for a sweep body: the field and the line it names.
InputError sweep_error(const std::string& body, const std::string& dir) {
  try {
    load_sweep(sweep_file(dir, body));
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << body;
  return InputError("");
}

TEST(SweepFile, BadSweepFilesNameTheField) {
  const std::string dir = testing::make_temp_dir();
  struct Case {
    std::string body, field, says;
    int line;
  };
  const std::vector<Case> cases = {
      {"parameters:\n  - {name: a, path: 'objects[fence].pose.xyz[0]', values: [1]}\n", "parameters[0].path",
       "no entry named 'fence'", 4},
      {"parameters:\n  - {name: a, path: 'robot.pose.xyz[0]', values: [1]}\n", "parameters[0].path", "the cell has no 'robot.pose'", 4},
      {"parameters:\n  - {name: a, path: 'task.points[40].r', values: [1]}\n", "parameters[0].path", "past its end", 4},
      {"parameters:\n  - {name: a, path: 'robot.urdf', values: [1]}\n", "parameters[0].path", "not a number", 4},
      {"parameters:\n  - {name: a, path: 'task.points[0].r', range: [0.5, 0.4], steps: 3}\n", "parameters[0].range", "empty range", 4},
      {"parameters:\n  - {name: a, path: 'task.points[0].r', values: []}\n", "parameters[0].values", "non-empty", 4},
      {"parameters:\n  - {name: a, path: 'task.points[0].r', values: [1], colour: red}\n", "parameters[0].colour", "unknown key", 4},
      {"max_variants: 8\nparameters:\n  - {name: a, path: 'task.points[0].r', range: [0.3, 0.4], steps: 3}\n"
       "  - {name: b, path: 'task.points[1].r', range: [0.3, 0.4], steps: 3}\n",
       "parameters", "more than max_variants = 8", 5},
      {"sampling: lhs\nsamples: 200001\nparameters:\n  - {name: a, path: 'task.points[0].r', range: [0.3, 0.4]}\n", "samples",
       "over max_variants", 4},
      {"sampling: lhs\nsamples: 4\nparameters:\n  - {name: a, path: 'task.points[0].r', range: [0.3, 0.4], steps: 2}\n",
       "parameters[0].steps", "grid", 6},
      {"sampling: random\nparameters: []\n", "sampling", "expected grid, lhs or sobol", 3},
      {"parameters:\n  - {name: a, path: 'task.points[0].r', values: [nan]}\n", "parameters[0].values[0]", "finite", 4},
      {"colour: red\nparameters: []\n", "colour", "unknown key", 3},
  };
  for (const Case& c : cases) {
    const InputError e = sweep_error(c.body, dir);
    EXPECT_EQ(e.field(), c.field) << c.body;
    EXPECT_NE(e.message().find(c.says), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_NE(e.file().find("sweep.yaml"), std::string::npos) << e.what();
  }
  // The base cell's own errors name the base cell.
  write(dir, "broken.yaml", "cellplan: 1\nrobot: {urdf: nowhere.urdf, tool_link: tip}\n");
  try {
    load_sweep(write(dir, "s.yaml", "cellplan_sweep: 1\ncell: broken.yaml\nparameters: []\n"));
    ADD_FAILURE() << "a broken base cell was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(e.file().find("broken.yaml"), std::string::npos) << e.what();
    EXPECT_EQ(e.field(), "robot.urdf");
  }
}

TEST(SweepFile, TheCliRefusesABadSweepWithExitTwoAndWritesNothing) {
  const std::string dir = testing::make_temp_dir();
  const std::string sweep = sweep_file(dir, "parameters:\n  - {name: a, path: 'objects[fence].pose.xyz[0]', values: [1]}\n");
  std::string out;
  EXPECT_EQ(run_command(cellplan("sweep '" + sweep + "' --out '" + dir + "/out'"), &out), 2) << out;
  EXPECT_NE(out.find("sweep.yaml:4: parameters[0].path: unknown parameter"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/out"));
  EXPECT_EQ(run_command(cellplan("sweep '" + sweep + "'"), &out), 2) << out;  // no --out
  EXPECT_EQ(run_command(cellplan("sweep --merge '" + dir + "'"), &out), 2) << out;  // not a sweep folder
  EXPECT_NE(out.find("not a sweep folder"), std::string::npos) << out;
}

// ---- whole sweeps ---------------------------------------------------------------------

TEST(Sweep, ATrayGridGivesOneRowPerVariantTheSameWithOneAndTwoThreads) {
  const std::string dir = testing::make_temp_dir();
  const std::string sweep = source_path("cells/sweeps/paper_tray_grid.yaml");
  std::string out1, out2;
  const int s1 = run_command(cellplan("sweep '" + sweep + "' --out '" + dir + "/j1' --jobs 1"), &out1);
  const int s2 = run_command(cellplan("sweep '" + sweep + "' --out '" + dir + "/j2' --jobs 2"), &out2);
  ASSERT_EQ(s1, 0) << out1;
  ASSERT_EQ(s2, 0) << out2;
  const auto t1 = table_without_times(dir + "/j1/results.csv");
  EXPECT_EQ(t1, table_without_times(dir + "/j2/results.csv"));
  ASSERT_EQ(t1.size(), 10u);  // header + 9 variants
  const testing::CsvTable t = testing::read_csv(dir + "/j1/results.csv");
  for (const char* c : {"tray_radius_scale", "tray_dz", "deployable", "cycle_time", "min_clearance", "reason", "plan_ms"}) {
    EXPECT_GE(t.column(c), 0) << c;
  }
  EXPECT_EQ(t.header[0], "tray_radius_scale");  // the parameters first
  // The tray moved out by 10 % puts the pick beyond reach: rows with their reason.
  std::size_t deployable = 0;
  double fastest = INFINITY;
  for (const auto& r : t.rows) {
    if (r[static_cast<std::size_t>(t.column("deployable"))] == "true") {
      ++deployable;
      fastest = std::min(fastest, std::stod(r[static_cast<std::size_t>(t.column("cycle_time"))]));
      EXPECT_EQ(r[static_cast<std::size_t>(t.column("reason"))], "");
    } else {
      EXPECT_NE(r[static_cast<std::size_t>(t.column("reason"))].find("unreachable"), std::string::npos);
      EXPECT_EQ(r[static_cast<std::size_t>(t.column("cycle_time"))], "");
    }
  }
  EXPECT_GT(deployable, 3u);
  EXPECT_LT(deployable, 9u);
  // best.yaml is a complete cell: planned on its own it gives the best row's cycle time.
  ASSERT_EQ(run_command(cellplan("plan '" + dir + "/j1/best.yaml' --out '" + dir + "/replan' --quiet"), &out1), 0) << out1;
  const YAML::Node plan = YAML::LoadFile(dir + "/replan/plan.json");
  EXPECT_EQ(plan["duration"].as<double>(), fastest);
  // The best variant keeps the cell's clearance (10 mm by default) from every object.
  const auto cell_of = [&](const std::vector<std::string>& r, const char* c) { return r[static_cast<std::size_t>(t.column(c))]; };
  for (const auto& r : t.rows) {
    if (cell_of(r, "deployable") != "true" || std::stod(cell_of(r, "cycle_time")) != fastest) continue;
    EXPECT_EQ(cell_of(r, "clearance_met"), "true");
    EXPECT_EQ(std::stod(cell_of(r, "required_clearance")), 0.01);
    EXPECT_GE(std::stod(cell_of(r, "min_clearance")), 0.01);
  }
  EXPECT_EQ(plan["collision"]["clearance"].as<double>(), 0.01);
  ASSERT_GT(plan["collision"]["closest_approaches"].size(), 0u);
  for (const auto& a : plan["collision"]["closest_approaches"]) {
    EXPECT_GE(a["distance"].as<double>(), a["clearance"].as<double>()) << a["body_a"].as<std::string>();
  }
  EXPECT_TRUE(fs::exists(dir + "/j1/best/report.html"));
  // sweep.html, opened in a browser: drawn without errors, offline.
  const std::string html = testing::read_file(dir + "/j1/sweep.html");
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));  // offline: the SVG namespace only
  EXPECT_EQ(html.find("https://"), std::string::npos);
  {
    const Json page = testing::page_selftest(dir + "/j1/sweep.html");
    ASSERT_TRUE(page.is_object()) << "sweep.html did not run its self-test";
    EXPECT_EQ(page["errors"], Json::array()) << page;
    EXPECT_EQ(page["cells"].get<int>(), 9) << page;  // a 3 × 3 grid
    EXPECT_GE(page["hatched"].get<int>(), 1) << page;  // the unreachable corner is marked
    EXPECT_EQ(page["colour_bar"], true) << page;
    EXPECT_EQ(page["best_report"], "best/report.html") << page;
    EXPECT_EQ(page["rows"].get<int>(), 9) << page;
    // Every axis says its unit: the parameters' (m, × for a scale) and the times' (s).
    for (const Json& label : page["axis_labels"]) {
      const std::string l = label.get<std::string>();
      EXPECT_TRUE(l.find(" (m)") != std::string::npos || l.find(" (s)") != std::string::npos || l.find(" (mm)") != std::string::npos ||
                  l.find(" (×)") != std::string::npos)
          << l;
    }
  }
  // results.jsonl: the same rows.
  std::ifstream jl(dir + "/j1/results.jsonl");
  std::string line;
  std::size_t lines = 0;
  while (std::getline(jl, line)) ++lines;
  EXPECT_EQ(lines, 9u);
}

TEST(Sweep, TheBestVariantIsTheFastestThatMetItsClearance) {
  // A row called deployable that did not keep its clearance (a shard written by another
  // build, say) is never recommended.
  std::vector<SweepRow> rows(3);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i].variant = i;
    rows[i].planned = rows[i].deployable = true;
    rows[i].clearance_met = true;
    rows[i].cycle_time = 3.0 - static_cast<double>(i);
  }
  EXPECT_EQ(best_row(rows), std::optional<std::size_t>(2));
  rows[2].clearance_met = false;
  EXPECT_EQ(best_row(rows), std::optional<std::size_t>(1));
  rows[1].deployable = false;
  EXPECT_EQ(best_row(rows), std::optional<std::size_t>(0));
  rows[0].clearance_met = false;
  EXPECT_EQ(best_row(rows), std::nullopt);
}

TEST(Sweep, AVariantTheCellRefusesIsARowWithItsReason) {
  const std::string dir = testing::make_temp_dir();
  const std::string sweep = sweep_file(dir,
      "parameters:\n  - {name: v, path: planner.velocity_limits, mode: scale, values: [-1, 1]}\n");
  std::string out;
  ASSERT_EQ(run_command(cellplan("sweep '" + sweep + "' --out '" + dir + "/out' --quiet"), &out), 0) << out;
  const testing::CsvTable t = testing::read_csv(dir + "/out/results.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0][static_cast<std::size_t>(t.column("deployable"))], "false");
  EXPECT_NE(t.rows[0][static_cast<std::size_t>(t.column("reason"))].find("not a valid cell: planner.velocity_limits"), std::string::npos)
      << t.rows[0][static_cast<std::size_t>(t.column("reason"))];
  EXPECT_EQ(t.rows[1][static_cast<std::size_t>(t.column("deployable"))], "true");
  // None deployable: exit 1, the table still written.
  const std::string none = sweep_file(dir, "parameters:\n  - {name: v, path: planner.velocity_limits, mode: scale, values: [-1]}\n", "none.yaml");
  EXPECT_EQ(run_command(cellplan("sweep '" + none + "' --out '" + dir + "/none'"), &out), 1) << out;
  EXPECT_NE(out.find("no variant of the sweep is deployable"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir + "/none/results.csv"));
  EXPECT_FALSE(fs::exists(dir + "/none/best.yaml"));
}

TEST(Sweep, AnInterruptedSweepResumesWithoutRedoingFinishedShards) {
  const std::string dir = testing::make_temp_dir();
  const std::string sweep = sweep_file(dir,
      "shard_size: 2\nparameters:\n  - {name: x, path: 'objects[obstacle].pose.xyz[0]', range: [-0.1, 0.1], steps: 7}\n");
  std::string out;
  // Killed (as by a node failure) right after its second shard file.
  const int killed = run_command("CELLPLAN_SWEEP_ABORT_AFTER=2 " + cellplan("sweep '" + sweep + "' --out '" + dir + "/out' --jobs 1"), &out);
  EXPECT_EQ(killed, 137) << out;
  EXPECT_FALSE(fs::exists(dir + "/out/results.csv"));
  std::vector<std::string> done;
  for (const auto& e : fs::directory_iterator(dir + "/out/shards")) done.push_back(e.path().string());
  ASSERT_EQ(done.size(), 2u);
  std::vector<ino_t> inodes;
  std::vector<std::string> texts;
  for (const std::string& f : done) {
    struct stat st {};
    ASSERT_EQ(::stat(f.c_str(), &st), 0);
    inodes.push_back(st.st_ino);
    texts.push_back(testing::read_file(f));
  }
  ASSERT_EQ(run_command(cellplan("sweep '" + sweep + "' --out '" + dir + "/out' --jobs 2"), &out), 0) << out;
  EXPECT_NE(out.find("4 shards; 2 shards already done, 3 variants to plan"), std::string::npos) << out;
  for (std::size_t i = 0; i < done.size(); ++i) {  // not rewritten: same inode, same bytes
    struct stat st {};
    ASSERT_EQ(::stat(done[i].c_str(), &st), 0);
    EXPECT_EQ(st.st_ino, inodes[i]);
    EXPECT_EQ(testing::read_file(done[i]), texts[i]);
  }
  // Assembling an unfinished sweep names the missing shards: exit 1, no table.
  fs::remove(dir + "/out/results.csv");
  fs::remove(done.back());
  EXPECT_EQ(run_command(cellplan("sweep --merge '" + dir + "/out'"), &out), 1) << out;
  EXPECT_NE(out.find("sweep not finished: 1 of 4 shards have no results:"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/out/results.csv"));
  ASSERT_EQ(run_command(cellplan("sweep '" + sweep + "' --out '" + dir + "/out' --quiet"), &out), 0) << out;
  // And the table is the one of an uninterrupted run.
  ASSERT_EQ(run_command(cellplan("sweep '" + sweep + "' --out '" + dir + "/fresh' --quiet"), &out), 0) << out;
  EXPECT_EQ(table_without_times(dir + "/out/results.csv"), table_without_times(dir + "/fresh/results.csv"));
  // A changed sweep file is not mixed into the old folder.
  std::ofstream(sweep, std::ios::app) << "seed: 2\n";
  EXPECT_EQ(run_command(cellplan("sweep '" + sweep + "' --out '" + dir + "/out'"), &out), 2) << out;
  EXPECT_NE(out.find("holds another sweep"), std::string::npos) << out;
}

TEST(Sweep, ProposalVariantsAreTheSameWithOneAndTwoThreads) {
  // Every variant plans OMPL detours, whose seed is global: concurrent variants must
  // not draw from each other's generator.
  const std::string dir = testing::make_temp_dir();
  const std::string sweep = source_path("cells/sweeps/pick_around_obstacle_lhs.yaml");
  std::string out;
  ASSERT_EQ(run_command(cellplan("sweep '" + sweep + "' --out '" + dir + "/j1' --jobs 1 --quiet"), &out), 0) << out;
  ASSERT_EQ(run_command(cellplan("sweep '" + sweep + "' --out '" + dir + "/j2' --jobs 2 --quiet"), &out), 0) << out;
  const auto t = table_without_times(dir + "/j1/results.csv");
  EXPECT_EQ(t, table_without_times(dir + "/j2/results.csv"));
  EXPECT_EQ(t.size(), 9u);
}

// ---- Slurm ----------------------------------------------------------------------------

/// A single-node Slurm cluster on localhost for one test (tests/slurm/local_cluster.sh),
/// stopped by PID when the test ends.
class LocalSlurm : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::make_temp_dir();
    std::string out;
    const int status = run_command(source_path("tests/slurm/local_cluster.sh") + " start '" + dir_ + "/cluster'", &out);
    ASSERT_EQ(status, 0) << "the local Slurm cluster did not start:\n" << out;
    conf_ = dir_ + "/cluster/slurm.conf";
  }
  void TearDown() override {
    std::string out;
    run_command(source_path("tests/slurm/local_cluster.sh") + " stop '" + dir_ + "/cluster'", &out);
  }
  std::string slurm(const std::string& args) const { return "SLURM_CONF='" + conf_ + "' " + cellplan(args); }
  std::string dir_, conf_;
};

TEST_F(LocalSlurm, TheSameSweepOnSlurmGivesTheSameTableAsTheLocalRun) {
  const std::string sweep = write(dir_, "sweep.yaml",
      "cellplan_sweep: 1\ncell: " + source_path("cells/paper_pick_place.yaml") +
      "\nshard_size: 3\nslurm: {cpus_per_task: 1}\nparameters:\n"
      "  - {name: obstacle_x, path: 'objects[obstacle].pose.xyz[0]', values: [-0.05, 0.0, 0.1]}\n"
      "  - {name: obstacle_y, path: 'objects[obstacle].pose.xyz[1]', range: [0.36, 0.44], steps: 3}\n");
  std::string out;
  ASSERT_EQ(run_command(cellplan("sweep '" + sweep + "' --out '" + dir_ + "/local' --quiet"), &out), 0) << out;
  ASSERT_EQ(run_command(slurm("sweep '" + sweep + "' --out '" + dir_ + "/slurm' --engine slurm"), &out), 0) << out;
  EXPECT_NE(out.find("job array"), std::string::npos) << out;
  EXPECT_EQ(table_without_times(dir_ + "/local/results.csv"), table_without_times(dir_ + "/slurm/results.csv"));
  const std::string script = testing::read_file(dir_ + "/slurm/slurm/sweep.sbatch");
  EXPECT_NE(script.find("--shard \"$SLURM_ARRAY_TASK_ID/3\""), std::string::npos) << script;
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(fs::exists(dir_ + "/slurm/slurm/shard-" + std::to_string(i) + ".log"));

  // --no-wait returns with the job id; --merge assembles the table once the array ran.
  ASSERT_EQ(run_command(slurm("sweep '" + sweep + "' --out '" + dir_ + "/later' --engine slurm --no-wait"), &out), 0) << out;
  EXPECT_FALSE(fs::exists(dir_ + "/later/results.csv"));
  int status = 1;
  for (int attempt = 0; attempt < 300 && status != 0; ++attempt) {  // up to 5 min on a loaded machine
    status = run_command(cellplan("sweep --merge '" + dir_ + "/later' --quiet"), &out);
    if (status != 0) {
      EXPECT_EQ(status, 1) << out;  // not finished yet: the missing shards are named
      EXPECT_NE(out.find("sweep not finished"), std::string::npos) << out;
      run_command("sleep 1", &out);
    }
  }
  ASSERT_EQ(status, 0) << out;
  EXPECT_EQ(table_without_times(dir_ + "/local/results.csv"), table_without_times(dir_ + "/later/results.csv"));
}

TEST_F(LocalSlurm, AFailedShardIsNamedAndARerunSubmitsItAlone) {
  const std::string sweep = write(dir_, "sweep.yaml",
      "cellplan_sweep: 1\ncell: " + source_path("cells/paper_pick_place.yaml") +
      "\nshard_size: 2\nparameters:\n"
      "  - {name: obstacle_x, path: 'objects[obstacle].pose.xyz[0]', range: [-0.1, 0.1], steps: 5}\n");
  std::string out;
  // Shard 1 of 3 fails on its node (the environment reaches the tasks: sbatch exports it).
  EXPECT_EQ(run_command("CELLPLAN_SWEEP_FAIL_SHARD=1 " + slurm("sweep '" + sweep + "' --out '" + dir_ + "/s' --engine slurm"), &out), 1)
      << out;
  EXPECT_NE(out.find("1 of 3 shards have no results: 1 (variants 2-3)"), std::string::npos) << out;
  EXPECT_NE(testing::read_file(dir_ + "/s/slurm/shard-1.log").find("shard 1 failed"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ + "/s/results.csv"));
  // The same command again: only shard 1 is submitted.
  ASSERT_EQ(run_command(slurm("sweep '" + sweep + "' --out '" + dir_ + "/s' --engine slurm"), &out), 0) << out;
  EXPECT_NE(out.find("2 shards already done, 2 variants to plan on Slurm"), std::string::npos) << out;
  EXPECT_NE(out.find("job array"), std::string::npos) << out;
  EXPECT_NE(out.find("(1) finished"), std::string::npos) << out;
  ASSERT_EQ(run_command(cellplan("sweep '" + sweep + "' --out '" + dir_ + "/local' --quiet"), &out), 0) << out;
  EXPECT_EQ(table_without_times(dir_ + "/local/results.csv"), table_without_times(dir_ + "/s/results.csv"));
}

TEST_F(LocalSlurm, ARunningArrayIsWaitedForNotSubmittedAgain) {
  const std::string sweep = write(dir_, "sweep.yaml",
      "cellplan_sweep: 1\ncell: " + source_path("cells/paper_pick_place.yaml") +
      "\nshard_size: 2\nparameters:\n"
      "  - {name: obstacle_x, path: 'objects[obstacle].pose.xyz[0]', values: [-0.05, 0.0, 0.05, 0.1]}\n");
  std::string out;
  // The tasks held 20 s each (CELLPLAN_SWEEP_SHARD_DELAY; sbatch exports the environment).
  ASSERT_EQ(run_command("CELLPLAN_SWEEP_SHARD_DELAY=20 " + slurm("sweep '" + sweep + "' --out '" + dir_ + "/s' --engine slurm --no-wait"),
                        &out), 0) << out;
  // At once: the merge says the array is still running, and does not advise a rerun.
  EXPECT_EQ(run_command(slurm("sweep --merge '" + dir_ + "/s'"), &out), 1) << out;
  EXPECT_NE(out.find("is still running"), std::string::npos) << out;
  EXPECT_EQ(out.find("run the same command again"), std::string::npos) << out;
  // A rerun meanwhile submits nothing.
  EXPECT_EQ(run_command(slurm("sweep '" + sweep + "' --out '" + dir_ + "/s' --engine slurm --no-wait"), &out), 1) << out;
  EXPECT_NE(out.find("sweep not submitted: job array"), std::string::npos) << out;
  // Once it has run, the merge assembles the table.
  int status = 1;
  for (int attempt = 0; attempt < 300 && status != 0; ++attempt) {
    status = run_command(slurm("sweep --merge '" + dir_ + "/s' --quiet"), &out);
    if (status != 0) run_command("sleep 1", &out);
  }
  ASSERT_EQ(status, 0) << out;
  EXPECT_TRUE(fs::exists(dir_ + "/s/results.csv"));
}

}  // namespace
}  // namespace cellplan
