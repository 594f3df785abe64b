// cellplan command line (CLI11: one subcommand, its own options and --help): a thin layer
// over the library.
//   cellplan plan CELL --out DIR [--metric time|energy] [--seed N] [--quiet]
//   cellplan check CELL [--json] [--metric ...] [--seed N] [--plan DIR]
//   cellplan export PLAN_DIR --format urscript|rapid|krl|csv [--period S] [--program servoj|movej] --out FILE
//   cellplan sweep SWEEP --out DIR [--jobs N] [--engine local|slurm] [--no-wait] [--shard I/N]
//   cellplan sweep --merge DIR
//   cellplan --version
// Exit status: 0 success / deployable, 1 no feasible plan / not deployable, 2 bad input,
// 3 internal error (out of memory, a bug): not the input's fault.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <new>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <chrono>

#include <CLI/CLI.hpp>

#include "cellplan/bench_report.h"
#include "cellplan/cell_loader.h"
#include "cellplan/check_report.h"
#include "cellplan/collision_scene.h"
#include "cellplan/controller_export.h"
#include "cellplan/error.h"
#include "cellplan/resource_limits.h"
#include "cellplan/xacro.h"
#include "cellplan/plan_output.h"
#include "cellplan/planner.h"
#include "cellplan/support_curve_proposal.h"
#include "cellplan/symbolic_model.h"
#include "cellplan/sweep.h"
#include "cellplan/pipeline.h"
#include "cellplan/parallel.h"
#include <sstream>
#include "cellplan/atomic_file.h"
#include "cellplan/output_folder.h"
#include "cellplan/json.h"
#include "cellplan/workspace.h"
#include <filesystem>

namespace {

constexpr int kOk = 0, kNotPlanned = 1, kBadInput = 2, kInternalError = 3;

const char* kSummary =
    "cellplan: plans a robot workcell (ELMO, MINPATH, time-optimal timing, collision checks, OMPL detours).\n"
    "exit status: 0 planned / deployable, 1 no feasible plan / not deployable, 2 bad input,\n"
    "             3 internal error (out of memory, a bug)";

struct Args {
  std::string command, cell, out;
  cellplan::PlanOverrides overrides;  ///< --seed, --metric
  bool quiet = false;
  bool json = false;
  int repeat = 10;
  bool symbols = false;
  std::vector<std::string> xacro_args;  ///< urdf: --arg NAME:=VALUE
  std::vector<std::string> packages;    ///< urdf: --package NAME=FOLDER
  int samples = 50000;
  std::string link;
  std::string format = "text", name;
  std::optional<std::string> export_format;
  double period = 0;
  std::string program = "servoj";
  std::string ompl_log;
  int ompl_runs = 10;
  double ompl_time = 1.0;
  int jobs = 0;
  std::string engine = "local";
  bool no_wait = false;
  std::string shard, merge;
  std::string plan_dir;  ///< check --plan DIR
  bool suggest_allowed = false;  ///< check --suggest-allowed
};

/// A count in [lo, hi], or bad input naming the flag.
void check_count(const std::string& flag, const std::string& v, long lo, long hi, const std::string& what) {
  char* end = nullptr;
  errno = 0;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end || errno == ERANGE || n < lo || n > hi) throw cellplan::InputError("", 0, flag, "expected " + what + ", got " + cellplan::excerpt(v));
}

/// A real number in [lo, hi], or bad input naming the flag.
void check_real(const std::string& flag, const std::string& v, double lo, double hi, const std::string& what) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || !(x >= lo && x <= hi)) throw cellplan::InputError("", 0, flag, "expected " + what + ", got " + cellplan::excerpt(v));
}

void check_seed(const std::string& v) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long x = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || *end || v[0] == '-' || v[0] == '+' || v[0] == ' ') {
    throw cellplan::InputError("", 0, "--seed", "expected a non-negative integer, got " + cellplan::excerpt(v));
  }
  if (errno == ERANGE || x > 9223372036854775807ull) {
    throw cellplan::InputError("", 0, "--seed", "must be at most 9223372036854775807, got " + cellplan::excerpt(v));
  }
}

/// A CLI11 validator that runs `check` on the option's text before CLI11 converts it:
/// a bad value is an InputError naming the flag, with the messages the tests and the
/// README show, and only a checked value reaches the typed variable.
CLI::Validator checked(std::function<void(const std::string&)> check) {
  return CLI::Validator(
      [check = std::move(check)](std::string& text) {
        check(text);
        return std::string();
      },
      "");
}

/// A typed option whose text is checked first (checked()).
template <class T>
CLI::Option* typed_option(CLI::App* c, const std::string& flag, T& value, const std::string& help,
                          std::function<void(const std::string&)> check) {
  return c->add_option(flag, value, help)->check(checked(std::move(check)));
}

CLI::Option* count_option(CLI::App* c, const std::string& flag, int& value, const std::string& help, long lo, long hi,
                          const std::string& what) {
  return typed_option(c, flag, value, help, [=](const std::string& v) { check_count(flag, v, lo, hi, what); });
}

CLI::Option* real_option(CLI::App* c, const std::string& flag, double& value, const std::string& help, double lo, double hi,
                         const std::string& what) {
  return typed_option(c, flag, value, help, [=](const std::string& v) { check_real(flag, v, lo, hi, what); });
}

/// The command line (CLI11): one subcommand with its own options and --help; a flag that
/// is unknown, misplaced or without its value is bad input naming the flag; values are
/// checked here with the messages the tests and the README show.
Args parse_args(int argc, char** argv) {
  static const std::vector<std::string> kCommands = {"plan", "check", "bench", "export", "sweep", "workspace", "equations", "urdf"};
  if (argc >= 2 && argv[1][0] != '-' && std::find(kCommands.begin(), kCommands.end(), argv[1]) == kCommands.end()) {
    throw cellplan::InputError("", 0, "", "unknown command '" + std::string(argv[1]) + "' (commands: plan, check, bench, export, sweep, workspace, equations, urdf)");
  }
  Args a;
  std::string export_format;
  CLI::App app(kSummary, "cellplan");
  app.require_subcommand(1, 1);
  app.fallthrough(false);
  auto cell_arg = [&](CLI::App* c, const std::string& what) { c->add_option("CELL", a.cell, what)->required(); };
  auto quiet = [&](CLI::App* c) { c->add_flag("--quiet", a.quiet, "print nothing but errors"); };
  auto seed_option = [&](CLI::App* c, const std::string& help) {
    c->add_option_function<std::uint64_t>("--seed", [&](const std::uint64_t& v) { a.overrides.seed = v; }, help)
        ->check(checked(check_seed));
  };
  auto planning = [&](CLI::App* c) {
    c->add_option_function<std::string>(
         "--metric", [&](const std::string& v) { a.overrides.metric = cellplan::parse_metric(v); },
         "MINPATH criterion: time (tau) or energy (rho); overrides planner.metric")
        ->check(checked([](const std::string& v) {
          try {
            (void)cellplan::parse_metric(v);
          } catch (const cellplan::InputError& e) {
            throw cellplan::InputError("", 0, "--metric", e.message());
          }
        }));
    seed_option(c, "random seed (ELMO's Monte-Carlo starts, OMPL); overrides planner.seed");
  };
  CLI::App* plan = app.add_subcommand("plan", "plan the cell; writes DIR/plan.json, trajectory.csv and .json, events.csv, the report");
  cell_arg(plan, "the cell file");
  plan->add_option("--out", a.out, "the output folder (replaced as a whole when the run completes)")->required();
  plan->add_option("--export", export_format, "also write the controller program into DIR: urscript|rapid|krl|csv (docs/export.md)");
  real_option(plan, "--period", a.period, "--export csv/urscript servoj: the controller's cycle in s (default: the robot's)", 1e-4, 1.0,
              "a period from 0.0001 to 1 s");
  plan->add_option("--program", a.program, "--export urscript: servoj (a fixed-rate stream) or movej (waypoints)");
  planning(plan);
  quiet(plan);
  CLI::App* check = app.add_subcommand("check", "deployment verdict: reachability, collisions, margins, cycle time");
  cell_arg(check, "the cell file");
  check->add_flag("--json", a.json, "print the verdict as JSON");
  check->add_option("--plan", a.plan_dir, "the verdict of the plan in DIR (a cellplan plan --out folder) without planning again");
  check->add_flag("--suggest-allowed", a.suggest_allowed,
                  "print the planner.collision.allowed lines for the link pairs that are adjacent or always or never in "
                  "contact in 1000 sampled configurations (as MoveIt's setup assistant finds them), without planning");
  planning(check);
  quiet(check);
  CLI::App* bench = app.add_subcommand("bench", "the whole plan N times: median/min/max wall and CPU time per stage");
  cell_arg(bench, "the cell file");
  count_option(bench, "--repeat", a.repeat, "plans (default 10)", 1, 100000, "a count from 1 to 100000");
  bench->add_flag("--json", a.json, "print the figures as JSON");
  bench->add_option("--ompl-log", a.ompl_log, "also benchmark OMPL's planners on the cell's joint-space query; OMPL's log (Planner Arena)");
  count_option(bench, "--ompl-runs", a.ompl_runs, "--ompl-log: runs per planner (default 10)", 1, 100000, "a count from 1 to 100000");
  real_option(bench, "--ompl-time", a.ompl_time, "--ompl-log: seconds per run (default 1)", 1e-6, 1e6, "a positive time in s");
  planning(bench);
  quiet(bench);
  CLI::App* exp = app.add_subcommand("export", "the planned motion as a controller program or a fixed-rate joint stream (docs/export.md)");
  exp->add_option("PLAN_DIR", a.cell, "the --out folder of a successful cellplan plan")->required();
  exp->add_option("--format", a.format, "urscript|rapid|krl|csv")->required();
  exp->add_option("--out", a.out, "the program file (krl: NAME.src, with NAME.dat beside it)")->required();
  real_option(exp, "--period", a.period, "csv and urscript servoj: the stream's period in s", 1e-4, 1.0, "a period from 0.0001 to 1 s");
  exp->add_option("--program", a.program, "urscript: servoj (a fixed-rate stream) or movej (waypoints)");
  quiet(exp);
  CLI::App* sweep = app.add_subcommand("sweep", "plan and check every variant of a layout sweep (docs/sweep.md); sweep --merge DIR assembles one");
  sweep->add_option("SWEEP", a.cell, "the sweep file");
  sweep->add_option("--out", a.out, "the sweep folder: results.csv, results.jsonl, best.yaml, best/, sweep.html (a rerun resumes)");
  count_option(sweep, "--jobs", a.jobs, "threads here (default: the machine's cores)", 1, 1024, "a thread count from 1 to 1024");
  sweep->add_option("--engine", a.engine, "local (default) or slurm (a job array)");
  sweep->add_flag("--no-wait", a.no_wait, "--engine slurm: submit and return (then sweep --merge DIR)");
  sweep->add_option("--shard", a.shard, "I/N: plan shard I only (what a Slurm array task runs)");
  sweep->add_option("--merge", a.merge, "assemble the table of the sweep in this folder, whose shards ran elsewhere");
  quiet(sweep);
  CLI::App* ws = app.add_subcommand("workspace", "the reachable positions within the joint limits: workspace.csv and workspace.json");
  cell_arg(ws, "the cell file");
  ws->add_option("--out", a.out, "the output folder")->required();
  count_option(ws, "--samples", a.samples, "random configurations (default 50000)", 1, 100000000, "a count");
  ws->add_option("--link", a.link, "the link whose positions are sampled (default: the guided frame)");
  seed_option(ws, "random seed of the samples; overrides planner.seed");
  quiet(ws);
  CLI::App* eq = app.add_subcommand("equations", "the robot's kinematics and equations of motion in closed form (docs/lagrange.md)");
  cell_arg(eq, "the cell file");
  eq->add_flag("--symbols", a.symbols, "keep lengths and masses as symbols");
  eq->add_option("--format", a.format, "text (default), latex or cpp");
  eq->add_option("--name", a.name, "cpp: the name of the generated function set");
  CLI::App* urdf = app.add_subcommand("urdf", "print the robot's URDF as cellplan reads it: a cell's robot.urdf, or a .xacro expanded");
  urdf->add_option("CELL_OR_XACRO", a.cell, "a cell file (its robot.urdf, xacro_args and packages) or a URDF/xacro file")->required();
  urdf->add_option("--arg", a.xacro_args, "a xacro file: $(arg NAME) as NAME:=VALUE (repeatable)");
  urdf->add_option("--package", a.packages, "a xacro file: package NAME's folder as NAME=FOLDER (repeatable; else ROS_PACKAGE_PATH, "
                                            "the ancestors' package.xml)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << (app.get_subcommands().empty() ? app.help() : app.get_subcommands().front()->help());
    std::exit(kOk);
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    if (app.get_subcommands().size() == 1 && !app.get_subcommands().front()->get_name().empty()) {
      what += " (cellplan " + app.get_subcommands().front()->get_name() + " --help lists its options)";
    } else {
      what += " (cellplan --help lists the commands)";
    }
    throw cellplan::InputError("", 0, "", what);
  }
  a.command = app.get_subcommands().front()->get_name();
  if (a.program != "servoj" && a.program != "movej") {
    throw cellplan::InputError("", 0, "--program", "expected servoj or movej, got " + cellplan::excerpt(a.program));
  }
  if (a.command == "sweep") {
    if (a.engine != "local" && a.engine != "slurm") throw cellplan::InputError("", 0, "--engine", "expected local or slurm, got " + cellplan::excerpt(a.engine));
    if (!a.merge.empty()) {
      if (!a.cell.empty() || !a.out.empty()) throw cellplan::InputError("", 0, "--merge", "takes the sweep folder only: cellplan sweep --merge DIR");
      if (!a.shard.empty() || a.engine != "local" || a.no_wait) {
        throw cellplan::InputError("", 0, "--merge", "assembles a finished sweep; --shard, --engine and --no-wait do not apply");
      }
      return a;
    }
    if (a.cell.empty()) throw cellplan::InputError("", 0, "", "expected cellplan sweep SWEEP --out DIR (or sweep --merge DIR)");
    if (a.out.empty()) throw cellplan::InputError("", 0, "--out", "sweep needs --out DIR");
    if (a.no_wait && a.engine != "slurm") throw cellplan::InputError("", 0, "--no-wait", "only with --engine slurm");
    if (!a.shard.empty() && a.engine != "local") throw cellplan::InputError("", 0, "--shard", "runs one shard here; not with --engine slurm");
    return a;
  }
  if (a.command == "equations" && a.format != "text" && a.format != "latex" && a.format != "cpp") {
    throw cellplan::InputError("", 0, "--format", "expected text, latex or cpp, got " + cellplan::excerpt(a.format));
  }
  if (a.command == "export") (void)cellplan::parse_export_format(a.format);
  if (!export_format.empty()) {
    try {
      (void)cellplan::parse_export_format(export_format);
    } catch (const cellplan::InputError& e) {
      throw cellplan::InputError("", 0, "--export", e.message());
    }
    a.export_format = export_format;
  }
  return a;
}

cellplan::ExportOptions export_options(const Args& args, const std::string& format, const std::string& name) {
  cellplan::ExportOptions eo;
  eo.format = cellplan::parse_export_format(format);
  eo.period = args.period;
  eo.urscript_movej = args.program == "movej";
  eo.name = name;
  return eo;
}

/// cellplan export PLAN_DIR --format F --out FILE: nothing is written unless every file is
/// complete and every check has passed.
/// cellplan urdf: the description as the loader reads it, so that a xacro's expansion
/// (and an error located in it) can be looked at.
int run_urdf(const Args& args) {
  const auto ends_with = [&](const std::string& tail) {
    return args.cell.size() >= tail.size() && args.cell.compare(args.cell.size() - tail.size(), tail.size(), tail) == 0;
  };
  cellplan::RobotDescriptionSource d;
  if (cellplan::is_xacro(args.cell) || ends_with(".urdf")) {
    d.path = args.cell;
  } else {
    d = cellplan::robot_description_source(args.cell);
  }
  for (const std::string& a : args.xacro_args) {
    const std::size_t eq = a.find(":=");
    if (eq == std::string::npos || eq == 0) throw cellplan::InputError("", 0, "--arg", "expected NAME:=VALUE, got " + cellplan::excerpt(a));
    d.args[a.substr(0, eq)] = a.substr(eq + 2);
  }
  for (const std::string& p : args.packages) {
    const std::size_t eq = p.find('=');
    if (eq == std::string::npos || eq == 0) throw cellplan::InputError("", 0, "--package", "expected NAME=FOLDER, got " + cellplan::excerpt(p));
    d.packages[p.substr(0, eq)] = p.substr(eq + 1);
  }
  if ((!args.xacro_args.empty() || !args.packages.empty()) && !cellplan::is_xacro(d.path)) {
    throw cellplan::InputError("", 0, args.xacro_args.empty() ? "--package" : "--arg", "only for a xacro file; " + d.path + " is not one");
  }
  if (!cellplan::is_xacro(d.path)) {
    std::cout << cellplan::read_input_file(d.path, cellplan::kMaxUrdfBytes, "URDF file");
    return kOk;
  }
  std::cout << cellplan::expand_xacro(d.path, d.args, d.packages, d.folders).text;
  return kOk;
}

int run_export(const Args& args) {
  namespace fs = std::filesystem;
  const fs::path out(args.out);
  std::error_code ec;
  if (fs::is_directory(out, ec)) throw cellplan::InputError("", 0, "--out", "'" + args.out + "' is a folder; give a file name");
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec)) throw cellplan::InputError("", 0, "--out", "folder '" + parent.string() + "' does not exist");
  cellplan::check_output_file(args.out, "--out");
  const cellplan::ExportFormat format = cellplan::parse_export_format(args.format);
  if (format == cellplan::ExportFormat::kKrl && out.extension() != ".src") {
    throw cellplan::InputError("", 0, "--out", "a KRL program is NAME.src (NAME.dat is written beside it), got " + cellplan::excerpt(args.out));
  }
  const std::string stem = out.stem().string();
  const std::string name = cellplan::program_name(stem);
  if (format == cellplan::ExportFormat::kKrl && name != stem) {
    throw cellplan::InputError("", 0, "--out", "KRL names the program after its file: '" + stem +
                                                   "' is not one (lower-case letters, digits and _, a letter first, at most 24)");
  }
  const cellplan::PlannedMotion motion = cellplan::read_plan_folder(args.cell);
  const cellplan::ExportResult exported = cellplan::export_motion(motion, export_options(args, args.format, name));
  if (!exported.exported()) {
    std::cerr << "cellplan: not exported: " << exported.refused << "\n";
    return kNotPlanned;
  }
  const std::vector<cellplan::ExportedFile>& files = exported.files;
  auto target = [&](const cellplan::ExportedFile& f) {
    fs::path path = out;
    if (files.size() > 1) path.replace_extension(f.extension);
    return path.string();
  };
  // Every target checked before the first is written: a device or FIFO is never replaced.
  for (const cellplan::ExportedFile& f : files) cellplan::check_output_file(target(f), "--out");
  for (auto it = files.rbegin(); it != files.rend(); ++it) {  // KRL: the .dat before the .src that uses it
    cellplan::write_file_atomically(target(*it), it->content);
  }
  if (!args.quiet) {
    std::cout << "exported " << motion.cell << " (" << cellplan::to_string(format) << ", cycle " << motion.duration << " s) to "
              << args.out << (files.size() > 1 ? " and its .dat" : "") << "\n";
  }
  return kOk;
}

/// The path of this program, for the Slurm tasks to run.
std::string this_program() {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the cellplan program (/proc/self/exe): " + ec.message());
  return p.string();
}

/// cellplan sweep: plans the missing shards (here or on Slurm), then merges the table.
int run_sweep(const Args& args) {
  const bool merging = !args.merge.empty();
  const std::string dir = merging ? args.merge : args.out;
  const cellplan::SweepSpec spec = cellplan::load_sweep(merging ? cellplan::recorded_sweep_file(dir) : args.cell);
  const std::vector<std::vector<double>> variants = cellplan::sweep_variants(spec);
  const std::vector<cellplan::Shard> shards = cellplan::sweep_shards(spec, variants.size());
  // A refused --shard writes nothing: it is checked before the folder is prepared.
  unsigned long i = 0, n = 0;
  if (!args.shard.empty()) {
    char slash = 0;
    std::istringstream in(args.shard);
    if (!(in >> i >> slash >> n) || slash != '/' || !in.eof() || i >= n) {
      throw cellplan::InputError("", 0, "--shard", "expected I/N with 0 <= I < N, got " + cellplan::excerpt(args.shard));
    }
    if (n != shards.size()) {
      throw cellplan::InputError("", 0, "--shard", "this sweep has " + std::to_string(shards.size()) + " shards, not " + std::to_string(n));
    }
  }
  cellplan::prepare_sweep_folder(spec, variants.size(), dir);
  const int jobs = cellplan::worker_threads(args.jobs);
  auto say = [&](const std::string& line) {
    if (!args.quiet) std::cerr << "cellplan sweep: " << line << "\n";
  };
  if (!args.shard.empty()) {  // one shard of a job array
    // Test seam: CELLPLAN_SWEEP_FAIL_SHARD=I makes shard I fail as a lost node would
    // (tests/sweep_test.cpp: the merge names it, a rerun submits it alone).
    if (const char* fail = std::getenv("CELLPLAN_SWEEP_FAIL_SHARD"); fail && std::to_string(i) == fail) {
      throw std::runtime_error("shard " + std::to_string(i) + " failed (CELLPLAN_SWEEP_FAIL_SHARD)");
    }
    // Test seam: CELLPLAN_SWEEP_SHARD_DELAY=S keeps each shard's task running S seconds
    // first, so that a merge or a rerun meets the array still running.
    if (const char* delay = std::getenv("CELLPLAN_SWEEP_SHARD_DELAY")) {
      std::this_thread::sleep_for(std::chrono::duration<double>(std::min(60.0, std::max(0.0, std::atof(delay)))));
    }
    const std::vector<cellplan::Shard> todo = cellplan::missing_shards({shards[i]}, dir);
    cellplan::run_shards(spec, variants, todo, dir, jobs);
    say("shard " + std::to_string(i) + "/" + std::to_string(n) + (todo.empty() ? " was already done" : " done"));
    return kOk;
  }
  if (!merging) {
    const std::vector<cellplan::Shard> missing = cellplan::missing_shards(shards, dir);
    std::size_t todo = 0;
    for (const cellplan::Shard& s : missing) todo += s.last - s.first;
    say(std::to_string(variants.size()) + " variants in " + std::to_string(shards.size()) + " shards; " +
        std::to_string(shards.size() - missing.size()) + " shards already done, " + std::to_string(todo) + " variants to plan" +
        (args.engine == "slurm" ? " on Slurm" : " on " + std::to_string(jobs) + " thread(s)"));
    if (args.engine == "slurm" && !missing.empty()) {
      // Submitting while this folder's array still runs would plan its shards twice.
      if (const std::optional<std::string> job = cellplan::recorded_slurm_job(dir)) {
        const std::optional<int> active = cellplan::active_slurm_tasks(*job);
        if (active && *active > 0) {
          std::cerr << "cellplan: sweep not submitted: job array " << *job << " of " << dir << " is still running (" << *active
                    << " tasks pending or running); merge when it has finished: cellplan sweep --merge " << dir << "\n";
          return kNotPlanned;
        }
      }
      const std::string id = cellplan::submit_slurm(spec, dir, missing, static_cast<int>(shards.size()), this_program(), !args.no_wait);
      say("job array " + id + " (" + cellplan::slurm_array_list(missing) + ") " + (args.no_wait ? "submitted" : "finished"));
      if (args.no_wait) {
        if (!args.quiet) std::cout << id << "\n";
        say("when it has run: cellplan sweep --merge " + dir);
        return kOk;
      }
    } else if (!missing.empty()) {
      auto last = std::chrono::steady_clock::now() - std::chrono::seconds(10);
      cellplan::run_shards(spec, variants, missing, dir, jobs, [&](const cellplan::SweepProgress& p) {
        const auto now = std::chrono::steady_clock::now();
        if (args.quiet || (p.done < p.total && now - last < std::chrono::seconds(1))) return;
        last = now;
        const double rate = p.elapsed_s > 0 ? p.done / p.elapsed_s : 0.0;
        std::ostringstream line;
        line.setf(std::ios::fixed);
        line.precision(1);
        line << p.done << "/" << p.total << " variants (" << p.deployable << " deployable), " << rate << "/s, ETA "
             << (rate > 0 ? (p.total - p.done) / rate : 0.0) << " s";
        say(line.str());
      });
    }
  }
  const cellplan::SweepResult result = cellplan::merge_sweep(spec, variants, dir);
  if (!result.missing.empty()) {
    std::cerr << "cellplan: sweep not finished: " << result.missing.size() << " of " << shards.size() << " shards have no results:";
    for (const cellplan::Shard& s : result.missing) {
      std::cerr << " " << s.index << " (variants " << s.first << "-" << s.last - 1 << ")";
    }
    std::cerr << "\n  their logs: " << dir << "/slurm/shard-<i>.log (Slurm); ";
    // A running array is waited for, not submitted again (that would plan its shards twice).
    const std::optional<std::string> job = cellplan::recorded_slurm_job(dir);
    const std::optional<int> active = job ? cellplan::active_slurm_tasks(*job) : std::nullopt;
    if (job && active && *active > 0) {
      std::cerr << "job array " << *job << " is still running (" << *active << " tasks pending or running): merge again when it"
                << " has finished (squeue -j " << *job << "); do not run the sweep again meanwhile\n";
    } else if (job && !active) {
      std::cerr << "if job array " << *job << " is still running (Slurm could not be asked here), merge again when it has"
                << " finished; once it has ended, run the same command again to plan them (finished shards are kept)\n";
    } else {
      std::cerr << "run the same command again to plan them (finished shards are kept)\n";
    }
    return kNotPlanned;
  }
  if (result.refused) {
    std::cerr << "cellplan: sweep not merged: " << *result.refused << "\n";
    return kNotPlanned;
  }
  std::size_t deployable = 0;
  for (const cellplan::SweepRow& r : result.rows) deployable += r.deployable ? 1 : 0;
  if (!args.quiet) {
    std::cout << "sweep " << spec.file << ": " << result.rows.size() << " variants, " << deployable << " deployable";
    if (result.best) {
      const cellplan::SweepRow& b = result.rows[*result.best];
      std::cout << "; fastest: variant " << b.variant << " (";
      for (std::size_t d = 0; d < spec.parameters.size(); ++d) {
        std::cout << (d ? ", " : "") << spec.parameters[d].name << " = " << cellplan::format_number(b.values[d]);
      }
      std::cout << "), cycle time " << b.cycle_time << " s";
    }
    std::cout << "\nwritten to " << dir << ": results.csv, results.jsonl, sweep.html" << (result.best ? ", best.yaml, best/" : "") << "\n";
  }
  if (!result.best) std::cerr << "cellplan: no variant of the sweep is deployable (reasons in " << dir << "/results.csv)\n";
  return result.best ? kOk : kNotPlanned;
}

/// The cell of a command, with the command line's overrides (--metric, --seed).
cellplan::Cell load_command_cell(const Args& args, double& load_ms) {
  const auto t_load = std::chrono::steady_clock::now();
  cellplan::Cell cell = cellplan::load_cell(args.cell);
  load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_load).count();
  cellplan::apply_overrides(cell, args.overrides);
  if (args.export_format) {  // a robot with no known convention is refused before planning
    cellplan::check_exportable(cell.controller, cell.group.dof(), cellplan::parse_export_format(*args.export_format), cell.name,
                                cell.file);
  }
  return cell;
}

int run_workspace(const Args& args, const cellplan::Cell& cell, cellplan::OutputFolder& out) {
  cellplan::WorkspaceOptions options;
  options.samples = args.samples;
  options.seed = cell.planner.seed;
  if (!args.link.empty()) {
    options.link = cell.robot.link_index(args.link);
    if (options.link < 0) throw cellplan::InputError("", 0, "--link", "link '" + args.link + "' is not in the URDF");
  }
  const cellplan::Workspace w = cellplan::sample_workspace(cell.robot, cell.group, options);
  std::string csv = "x,y,z\n";
  for (const Eigen::Vector3d& p : w.points) {
    csv += cellplan::format_number(p.x()) + "," + cellplan::format_number(p.y()) + "," + cellplan::format_number(p.z()) + "\n";
  }
  cellplan::Json j = cellplan::Json::object();
  j["cell"] = cell.name;
  j["link"] = cell.robot.links[static_cast<std::size_t>(options.link >= 0 ? options.link : cell.group.tool_link)].name;
  j["samples"] = args.samples;
  j["r_min"] = w.r_min;
  j["zeta_min"] = w.zeta_min;
  j["resolution"] = w.resolution;
  cellplan::Json cells = cellplan::Json::array();
  for (const auto& col : w.occupied) {
    std::vector<int> v(col.begin(), col.end());
    cells.push_back(cellplan::Json(v));
  }
  j["section"] = cells;
  out.add("workspace.csv", csv);
  out.add("workspace.json", cellplan::dump_json(j));
  out.commit();
  if (!args.quiet) std::cout << "workspace of " << cell.name << ": " << w.points.size() << " samples, section "
                             << w.occupied.size() << " x " << (w.occupied.empty() ? 0 : w.occupied[0].size())
                             << " cells of " << w.resolution << " m, written to " << args.out << "\n";
  return kOk;
}

int run_equations(const Args& args, const cellplan::Cell& cell) {
  cellplan::SymbolicOptions options;
  options.symbols = args.symbols;
  const cellplan::SymbolicModel m = cellplan::symbolic_model(cell.robot, cell.group, options);
  if (args.format == "latex") std::cout << cellplan::equations_latex(m);
  else if (args.format == "cpp") std::cout << cellplan::equations_cpp(m, args.name.empty() ? cell.robot.name : args.name);
  else std::cout << cellplan::equations_text(m);
  return kOk;
}

/// Plans the cell --repeat times (the collision scene built once and timed, each plan
/// with a fresh checker) and reports the stage times; --ompl-log benchmarks OMPL alone.
int run_bench(const Args& args, const cellplan::Cell& cell, double load_ms) {
  if (!args.ompl_log.empty()) cellplan::check_output_file(args.ompl_log, "--ompl-log");
  // Collision checking whenever the robot or the cell has geometry.
  std::optional<cellplan::CollisionScene> scene;
  std::optional<cellplan::CollisionChecker> checker;
  const auto t_scene = std::chrono::steady_clock::now();
  if (cell.planner.collision_checking && cellplan::has_collision_geometry(cell)) {
    scene.emplace(cell);
    checker.emplace(*scene);
  }
  const double scene_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_scene).count();
  std::vector<cellplan::Plan> plans;
  for (int r = 0; r < args.repeat; ++r) {
    std::optional<cellplan::CollisionChecker> fresh;  // a fresh context: counters per plan
    if (scene) fresh.emplace(*scene);
    plans.push_back(cellplan::plan_task(cell, fresh ? &*fresh : nullptr));
    if (fresh) plans.back().collision.distance_queries = fresh->distance_queries();
  }
  const cellplan::BenchReport report = cellplan::bench_report(cell.name, plans, load_ms, scene_ms);
  if (args.json) std::cout << cellplan::dump_json(cellplan::bench_to_json(report));
  else if (!args.quiet) std::cout << cellplan::bench_table(report);
  if (!args.ompl_log.empty()) {
    if (!checker) throw cellplan::InputError(args.cell, 0, "", "--ompl-log needs a cell with collision geometry");
    const cellplan::Plan& p = plans.back();
    if (!p.path.found) throw cellplan::InputError(args.cell, 0, "", "--ompl-log needs a cell that plans (status " + std::string(cellplan::to_string(p.status)) + ")");
    // The query: the planned configurations at the first and the last support point.
    const int last = p.graph.num_layers() - 1;
    const Eigen::VectorXd qa = Eigen::Map<const Eigen::VectorXd>(p.graph.config(0, p.path.sequence.front()), p.graph.dof);
    const Eigen::VectorXd qb = Eigen::Map<const Eigen::VectorXd>(p.graph.config(last, p.path.sequence.back()), p.graph.dof);
    cellplan::write_ompl_benchmark_log(cell, *checker, {qa}, {qb}, args.ompl_log, args.ompl_runs, args.ompl_time, cell.planner.seed);
    if (!args.quiet && !args.json) std::cout << "OMPL benchmark log written to " << args.ompl_log << "\n";
  }
  return plans.back().status == cellplan::PlanStatus::kSuccess ? kOk : kNotPlanned;
}

/// check --suggest-allowed: the pairs as YAML to paste, each with its reason.
int run_suggest_allowed(const Args& args, const cellplan::Cell& cell) {
  constexpr int kSamples = 1000;
  const std::vector<cellplan::AllowedPair> pairs = cellplan::suggested_allowed_pairs(cell, kSamples);
  if (args.json) {
    cellplan::Json j = cellplan::Json::array();
    for (const cellplan::AllowedPair& p : pairs) {
      cellplan::Json o = cellplan::Json::object();
      o["a"] = p.a;
      o["b"] = p.b;
      o["reason"] = p.reason;
      j.push_back(o);
    }
    std::cout << cellplan::dump_json(j);
    return kOk;
  }
  std::cout << "# " << cell.name << ": link pairs found in " << kSamples
            << " sampled configurations, as MoveIt's setup assistant finds them.\n"
               "# Adjacent and always-touching pairs are left out of the checks already; a never-touching\n"
               "# pair is checked until it is listed. Paste the lines you accept into the cell file:\n"
               "planner:\n  collision:\n    allowed:\n";
  for (const cellplan::AllowedPair& p : pairs) {
    // As JSON strings: valid YAML whatever the link names hold.
    std::cout << "      - [" << cellplan::Json(p.a).dump() << ", " << cellplan::Json(p.b).dump() << "]  # " << p.reason << "\n";
  }
  if (pairs.empty()) std::cout << "      []  # none found\n";
  return kOk;
}

int run_check(const Args& args, const cellplan::Cell& cell) {
  if (args.suggest_allowed) {
    if (!args.plan_dir.empty()) throw cellplan::InputError("", 0, "--suggest-allowed", "samples the cell's robot; not with --plan");
    return run_suggest_allowed(args, cell);
  }
  if (!args.plan_dir.empty()) {
    // The folder's verdict, written when it was planned from these very files.
    if (args.overrides.seed || args.overrides.metric) {
      throw cellplan::InputError("", 0, args.overrides.seed ? "--seed" : "--metric",
                                 "the plan in --plan's folder keeps the seed and metric it was planned with; "
                                 "check without --plan to plan again with others");
    }
    const cellplan::Json doc = cellplan::read_check_document(args.plan_dir, cell);
    if (args.json) std::cout << cellplan::dump_json(doc);
    else if (!args.quiet) std::cout << cellplan::check_text(doc);
    return doc.at("deployable").get<bool>() ? kOk : kNotPlanned;
  }
  const cellplan::Plan plan = cellplan::plan_with_checks(cell);
  const cellplan::CheckVerdict verdict = cellplan::check_verdict(cell, plan);
  if (args.json) std::cout << cellplan::dump_json(cellplan::check_to_json(cell, plan, verdict));
  else if (!args.quiet) std::cout << cellplan::check_table(cell, plan, verdict);
  return verdict.deployable ? kOk : kNotPlanned;
}

int run_plan(const Args& args, const cellplan::Cell& cell, cellplan::OutputFolder& out) {
  const cellplan::Plan plan = cellplan::plan_with_checks(cell);
  const cellplan::CheckVerdict verdict = cellplan::add_plan_outputs(out, cell, plan);
  std::string refused;
  if (args.export_format && plan.status == cellplan::PlanStatus::kSuccess) {
    // The program from the documents just written, exactly as `cellplan export DIR` reads them.
    const cellplan::PlannedMotion motion =
        cellplan::read_plan_documents(*out.content("plan.json"), *out.content("trajectory.json"), args.out);
    cellplan::ExportOptions eo = export_options(args, *args.export_format, cellplan::program_name(cell.name));
    const cellplan::ExportResult exported = cellplan::export_motion(motion, eo);
    for (const cellplan::ExportedFile& f : exported.files) out.add(eo.name + f.extension, f.content);
    refused = exported.refused;
  }
  out.commit();
  if (!args.quiet) std::cout << cellplan::plan_summary(cell, plan, verdict);
  if (plan.status != cellplan::PlanStatus::kSuccess) {
    for (const std::string& d : plan.diagnosis) std::cerr << "cellplan: not planned: " << d << "\n";
    return kNotPlanned;
  }
  if (!refused.empty()) {
    std::cerr << "cellplan: not exported: " << refused << "\n";
    return kNotPlanned;
  }
  return kOk;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--version") {
    std::cout << "cellplan " << CELLPLAN_VERSION << "\n";
    return kOk;
  }
  Args args;
  try {
    args = parse_args(argc, argv);
  } catch (const cellplan::InputError& e) {
    std::cerr << "cellplan: error: " << e.what() << "\n";
    return kBadInput;
  }
  try {
    // A test seam: CELLPLAN_FAULT=out_of_memory|internal makes the run fail as if it had
    // run out of memory or hit a bug (tests/hostile_input_test.cpp checks exit 3).
    if (const char* fault = std::getenv("CELLPLAN_FAULT")) {
      if (std::string(fault) == "out_of_memory") throw std::bad_alloc();
      if (std::string(fault) == "internal") throw std::logic_error("fault injected by CELLPLAN_FAULT");
    }
    if (args.command == "export") return run_export(args);
    if (args.command == "sweep") return run_sweep(args);
    if (args.command == "urdf") return run_urdf(args);
    // The output folder is checked before any work: a bad --out is bad input.
    std::optional<cellplan::OutputFolder> out;
    if (args.command == "plan" || args.command == "workspace") out.emplace(args.out);
    double load_ms = 0;
    const cellplan::Cell cell = load_command_cell(args, load_ms);
    if (args.command == "workspace") return run_workspace(args, cell, *out);
    if (args.command == "equations") return run_equations(args, cell);
    if (args.command == "bench") return run_bench(args, cell, load_ms);
    if (args.command == "check") return run_check(args, cell);
    return run_plan(args, cell, *out);
  } catch (const cellplan::InputError& e) {
    std::cerr << "cellplan: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "cellplan: internal error: out of memory (the job is too large for this machine; the input may be "
                 "fine)\n";
    return kInternalError;
  } catch (const std::exception& e) {
    std::cerr << "cellplan: internal error: " << e.what() << " (not a problem of the input; please report it)\n";
    return kInternalError;
  }
}
