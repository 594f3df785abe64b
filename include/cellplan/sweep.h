// Layout sweep (`cellplan sweep`, docs/sweep.md): many variants of one cell — object
// poses, the robot's base, task points, limits scaled — each planned and checked as
// `cellplan check` does, one row per variant. Variants are cut into shards of a fixed
// size; a shard's rows are written as one JSONL file when it is complete, so a sweep
// resumes where it stopped and runs the same on one machine or as a Slurm job array.
// The table depends on the sweep file and the base cell only: not on the thread count,
// the engine or the order in which shards finish.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cellplan/json.h"

namespace cellplan {

enum class SweepSampling { kGrid, kLatinHypercube, kSobol };
/// How a parameter's value changes the cell: replaces the number, is added to it, or
/// multiplies it (a number or every number of a list, e.g. planner.velocity_limits).
enum class SweepMode { kSet, kOffset, kScale };

struct SweepParameter {
  std::string name;
  std::vector<std::string> paths;  ///< in the base cell, e.g. objects[obstacle].pose.xyz[0]
  SweepMode mode = SweepMode::kSet;
  std::vector<double> values;      ///< grid: the listed values, or the range's steps
  double lo = 0.0, hi = 0.0;       ///< the range (lhs and sobol sample it)
  int line = 0;                    ///< in the sweep file
};

struct SlurmOptions {
  std::string partition;             ///< empty: the cluster's default
  std::string time;                  ///< per shard, sbatch --time; empty: the partition's
  int cpus_per_task = 1;
  std::vector<std::string> options;  ///< more sbatch options, passed as given
  int max_array_size = 1001;         ///< the cluster's MaxArraySize (Slurm's default 1001)
};

struct SweepSpec {
  std::string file;       ///< the sweep file, absolute
  std::string cell_file;  ///< the base cell, absolute
  std::string cell_text;  ///< its text as read
  SweepSampling sampling = SweepSampling::kGrid;
  int samples = 0;        ///< lhs and sobol
  std::uint64_t seed = 1;
  std::vector<SweepParameter> parameters;
  int shard_size = 8;
  long long max_variants = 100000;
  SlurmOptions slurm;
  std::string fingerprint;  ///< of the sweep file's and the base cell's text (hex)
};

/// Loads and validates a sweep file. Throws InputError naming the file, line and field
/// for: malformed YAML, an unknown key, a path not in the base cell (or not a number
/// there), an empty range or value list, a variant count over max_variants; the base
/// cell must itself load (its own errors name it).
SweepSpec load_sweep(const std::string& path);

/// The number of variants (grid: the product of the value counts; lhs, sobol: samples).
long long variant_count(const SweepSpec& spec);

/// The parameter values of every variant, in order (grid: the last parameter fastest).
std::vector<std::vector<double>> sweep_variants(const SweepSpec& spec);

/// A variant as a complete cell file. Relative file names of the base cell are written
/// relative to `folder` (absolute when it is empty).
std::string variant_cell_text(const SweepSpec& spec, const std::vector<double>& values,
                              const std::string& folder = "");

/// Low-discrepancy and stratified samples in [0, 1)^dims. Sobol: Joe and Kuo's
/// direction numbers (up to 16 dimensions), digitally shifted by the seed (which keeps
/// their net property). Latin hypercube: one sample per stratum and dimension.
std::vector<std::vector<double>> sobol_points(int count, int dims, std::uint64_t seed);
std::vector<std::vector<double>> latin_hypercube(int count, int dims, std::uint64_t seed);
constexpr int kMaxSobolDimensions = 16;

struct SweepRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::size_t variant = 0;
  std::vector<double> values;     ///< per parameter
  bool planned = false;           ///< a motion was planned (it may still not be deployable)
  bool deployable = false;
  double cycle_time = kNaN;       ///< s
  double min_clearance = kNaN;    ///< m, along the planned motion (NaN: not checked)
  std::string clearance_between;  ///< "body_a/body_b" of the closest approach
  double required_clearance = kNaN;  ///< m, the variant's planner.clearance (objects)
  /// No pair came within its clearance along the planned motion (true when the cell has
  /// no collision geometry to keep clear; false when nothing was planned).
  bool clearance_met = false;
  double peak_torque_ratio = kNaN;    ///< max over drives of peak |τ| / effort limit
  double peak_velocity_ratio = kNaN;  ///< max over drives of peak |q̇| / v_max
  double joint_margin = kNaN;     ///< smallest distance of the motion to a position limit
  int inserted_points = 0;
  std::string reason;             ///< why not deployable (empty when deployable)
  double plan_ms = 0.0;           ///< wall-clock time of load, plan and check
};

/// Loads, plans and checks one variant. Never throws for the variant's own faults: a
/// value the cell refuses or a failed plan is a row with its reason.
SweepRow evaluate_variant(const SweepSpec& spec, std::size_t variant, const std::vector<double>& values,
                          int planner_threads = 1);

/// One row as a record: variant, parameters (by name), planned, deployable, cycle_time,
/// min_clearance, ..., reason, plan_ms; a number not measured is null. results.jsonl and
/// sweep.html write it.
Json row_to_json(const SweepSpec& spec, const SweepRow& row);
/// One row as a JSON line, and back (throws InputError naming `where` on a bad line).
std::string row_to_json_line(const SweepSpec& spec, const SweepRow& row);
SweepRow row_from_json_line(const SweepSpec& spec, const std::string& line, const std::string& where);

/// The table as CSV: the parameter names, then variant, deployable, cycle_time,
/// min_clearance, required_clearance, clearance_met, clearance_between, peak_torque_ratio, peak_velocity_ratio,
/// joint_margin, inserted_points, reason, plan_ms.
std::string results_csv(const SweepSpec& spec, const std::vector<SweepRow>& rows);

/// The fastest deployable row that met its clearance (ties: the lowest variant), or none.
std::optional<std::size_t> best_row(const std::vector<SweepRow>& rows);

/// Rows that no other deployable row beats in both cycle time and clearance, by cycle time.
std::vector<std::size_t> pareto_front(const std::vector<SweepRow>& rows);

/// What sweep.html shows: the parameters (with their units), every row, the best row and
/// the Pareto front (indices into rows), the best variant's report (or empty).
Json sweep_page_data(const SweepSpec& spec, const std::vector<SweepRow>& rows, const std::string& report_link);
/// sweep.html: offline, one file (the page's web code with sweep_page_data inline).
std::string sweep_html(const SweepSpec& spec, const std::vector<SweepRow>& rows, const std::string& report_link);

// ---- the sweep folder --------------------------------------------------------------

/// Variants [first, last) of a shard.
struct Shard {
  int index = 0;
  std::size_t first = 0, last = 0;
};
std::vector<Shard> sweep_shards(const SweepSpec& spec, std::size_t variants);

/// Prepares DIR for the sweep: creates it with DIR/sweep.json (the sweep file, its
/// fingerprint, variant and shard counts), or checks that an existing DIR holds this
/// same sweep (InputError naming --out otherwise).
void prepare_sweep_folder(const SweepSpec& spec, std::size_t variants, const std::string& dir);

/// The sweep file recorded in DIR/sweep.json (InputError naming --merge if none).
std::string recorded_sweep_file(const std::string& dir);

/// Shards with no complete DIR/shards file.
std::vector<Shard> missing_shards(const std::vector<Shard>& shards, const std::string& dir);

struct SweepProgress {
  std::size_t done = 0, total = 0, deployable = 0;
  double elapsed_s = 0.0;
};

/// Plans the variants of `shards` on `jobs` threads and writes each shard's file when it
/// is complete. `progress` is called after every variant (from one thread at a time).
void run_shards(const SweepSpec& spec, const std::vector<std::vector<double>>& variants,
                const std::vector<Shard>& shards, const std::string& dir, int jobs,
                const std::function<void(const SweepProgress&)>& progress = {});

struct SweepResult {
  std::vector<SweepRow> rows;
  std::vector<Shard> missing;    ///< shards with no file (then nothing else is written)
  std::optional<std::size_t> best;
  /// Set when the best row disagrees with its variant re-planned (a shard edited or of
  /// another build): the message names the shard and its line; nothing was written.
  std::optional<std::string> refused;
};

/// Reads every shard of DIR (each row validated: InputError naming the shard file, line
/// and field) and, when none is missing and the best row re-plans to its cycle time,
/// writes results.csv, results.jsonl, best.yaml (and best/, its planned outputs and
/// report) and sweep.html — all computed before the first is written.
SweepResult merge_sweep(const SweepSpec& spec, const std::vector<std::vector<double>>& variants,
                        const std::string& dir);

// ---- Slurm ---------------------------------------------------------------------------

/// The batch script of the job array (one task per shard, each `cellplan sweep --shard`).
std::string slurm_batch_script(const SweepSpec& spec, const std::string& dir, const std::string& cellplan,
                               int shard_count);

/// "0-3,7,9-10": Slurm's --array list of the shards.
std::string slurm_array_list(const std::vector<Shard>& shards);

/// Submits the missing shards as a job array with sbatch (waits for the array when
/// `wait`); returns the job id. Throws InputError naming --engine when sbatch is missing or
/// refuses the job.
std::string submit_slurm(const SweepSpec& spec, const std::string& dir, const std::vector<Shard>& shards,
                         int shard_count, const std::string& cellplan, bool wait);

/// The job array last submitted for the sweep in `dir` (DIR/slurm/job_id), if any.
std::optional<std::string> recorded_slurm_job(const std::string& dir);

/// How many tasks of job `id` Slurm still has pending or running (squeue); nullopt when
/// Slurm cannot be asked (no squeue, no cluster configured here).
std::optional<int> active_slurm_tasks(const std::string& id);

}  // namespace cellplan
