// The Slurm engine of a sweep: one job array, a task per shard, each task running
// `cellplan sweep SWEEP --out DIR --shard i/N` on its node and writing its shard file
// into DIR (a folder every node sees). Slurm schedules, retries and accounts; cellplan
// only submits, waits (sbatch --wait) and merges.

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "cellplan/atomic_file.h"
#include "cellplan/error.h"
#include "cellplan/subprocess.h"
#include "cellplan/sweep.h"

namespace cellplan {
namespace {

namespace fs = std::filesystem;

/// 'text' for sh, with every ' written as '\''.
std::string shell_quote(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::string slurm_array_list(const std::vector<Shard>& shards) {
  std::string out;
  for (std::size_t i = 0; i < shards.size();) {
    std::size_t k = i;
    while (k + 1 < shards.size() && shards[k + 1].index == shards[k].index + 1) ++k;
    out += (out.empty() ? "" : ",") + std::to_string(shards[i].index);
    if (k > i) out += "-" + std::to_string(shards[k].index);
    i = k + 1;
  }
  return out;
}

std::string slurm_batch_script(const SweepSpec& spec, const std::string& dir, const std::string& cellplan, int shard_count) {
  const std::string abs_dir = fs::absolute(dir).lexically_normal().string();
  std::ostringstream s;
  s << "#!/bin/sh\n"
    << "# A layout sweep's job array, written by cellplan sweep --engine slurm: task i plans\n"
    << "# shard i of " << shard_count << " and writes " << abs_dir << "/shards/shard-<i>.jsonl.\n"
    << "#SBATCH --job-name=cellplan-sweep\n"
    << "#SBATCH --output=" << abs_dir << "/slurm/shard-%a.log\n"
    << "#SBATCH --cpus-per-task=" << spec.slurm.cpus_per_task << "\n";
  if (!spec.slurm.partition.empty()) s << "#SBATCH --partition=" << spec.slurm.partition << "\n";
  if (!spec.slurm.time.empty()) s << "#SBATCH --time=" << spec.slurm.time << "\n";
  for (const std::string& o : spec.slurm.options) s << "#SBATCH " << o << "\n";
  s << "exec " << shell_quote(cellplan) << " sweep " << shell_quote(spec.file) << " --out " << shell_quote(abs_dir)
    << " --shard \"$SLURM_ARRAY_TASK_ID/" << shard_count << "\" --jobs " << spec.slurm.cpus_per_task << " --quiet\n";
  return s.str();
}

std::string submit_slurm(const SweepSpec& spec, const std::string& dir, const std::vector<Shard>& shards, int shard_count,
                         const std::string& cellplan, bool wait) {
  if (shard_count > spec.slurm.max_array_size - 1) {
    throw InputError(spec.file, 0, "shard_size",
                     std::to_string(shard_count) + " shards, more than the cluster's MaxArraySize of " +
                         std::to_string(spec.slurm.max_array_size) + " allows (array indices 0.." +
                         std::to_string(spec.slurm.max_array_size - 1) + "): raise shard_size, or slurm.max_array_size if the cluster's is larger");
  }
  const fs::path slurm_dir = fs::path(dir) / "slurm";
  std::error_code ec;
  fs::create_directories(slurm_dir, ec);
  if (ec) throw InputError("", 0, "--out", "cannot create " + slurm_dir.string() + ": " + ec.message());
  const std::string script = (slurm_dir / "sweep.sbatch").string();
  write_file_atomically(script, slurm_batch_script(spec, dir, cellplan, shard_count));
  std::vector<std::string> argv = {"sbatch", "--parsable", "--array=" + slurm_array_list(shards)};
  if (wait) argv.push_back("--wait");
  argv.push_back(script);
  const ProgramRun f = run_program(argv, "", 0, true);
  if (f.status == 127 || f.status < 0) {
    throw InputError("", 0, "--engine", "slurm: cannot run sbatch (Debian package slurm-client): " + f.output);
  }
  // The job id is the first line ("123" or "123;cluster"); with --wait, sbatch's status
  // is that of the array (non-zero when a task failed), which the merge reports shard by shard.
  const std::string first = f.output.substr(0, f.output.find('\n'));
  const std::string id = first.substr(0, first.find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw InputError("", 0, "--engine", "slurm: sbatch refused the job array: " + f.output);
  }
  // Recorded so that a merge or a rerun can ask whether the array is still running.
  write_file_atomically((slurm_dir / "job_id").string(), id + "\n");
  return id;
}

std::optional<std::string> recorded_slurm_job(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "slurm" / "job_id");
  std::string id;
  if (!(in >> id) || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return id;
}

std::optional<int> active_slurm_tasks(const std::string& id) {
  // One line per task not yet ended, its state (PENDING, RUNNING, COMPLETING, ...); an
  // ended job is not listed (squeue exits 0 with no lines, or 1 for an id it has dropped).
  const ProgramRun f = run_program({"squeue", "-h", "-r", "-j", id, "-o", "%T"}, "", 0, true);
  if (f.status != 0) {
    if (f.status == 1 && f.output.find("Invalid job id") != std::string::npos) return 0;
    return std::nullopt;
  }
  int active = 0;
  std::istringstream lines(f.output);
  std::string state;
  while (lines >> state) active += state != "COMPLETED" && state != "FAILED" && state != "CANCELLED" ? 1 : 0;
  return active;
}

}  // namespace cellplan
