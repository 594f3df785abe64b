// Planning the variants of a sweep, the shard files, and the merged table.
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <thread>


#include "cellplan/atomic_file.h"
#include "cellplan/cell_loader.h"
#include "cellplan/check_report.h"
#include "cellplan/error.h"
#include "cellplan/json.h"
#include "cellplan/output_folder.h"
#include "cellplan/plan_output.h"
#include "cellplan/resource_limits.h"
#include "cellplan/pipeline.h"
#include "cellplan/sweep.h"

namespace cellplan {
namespace {

namespace fs = std::filesystem;

/// The name a variant goes by in messages; its folder is the base cell's, so nothing
/// about it differs from the base cell but the changed numbers.
std::string variant_name(const SweepSpec& spec, std::size_t variant) {
  return spec.cell_file + " (variant " + std::to_string(variant) + ")";
}

Json number_or_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

double number_from(const Json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return SweepRow::kNaN;
  return it->get<double>();
}

std::string csv_field(const std::string& text) {
  // A text cell a spreadsheet would read as a formula (=, +, -, @, or a tab or CR first)
  // gets a leading apostrophe, as OWASP's advice on CSV injection has it.
  std::string s = text;
  if (!s.empty() && std::string("=+-@\t\r").find(s[0]) != std::string::npos) s = "'" + s;
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string csv_number(double x) { return std::isfinite(x) ? format_number(x) : ""; }

std::string shard_file(const std::string& dir, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "shard-%05d.jsonl", index);
  return (fs::path(dir) / "shards" / name).string();
}

}  // namespace

SweepRow evaluate_variant(const SweepSpec& spec, std::size_t variant, const std::vector<double>& values, int planner_threads) {
  const auto t0 = std::chrono::steady_clock::now();
  SweepRow row;
  row.variant = variant;
  row.values = values;
  auto done = [&]() {
    row.plan_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return row;
  };
  Cell cell;
  try {
    cell = load_cell_text(variant_name(spec, variant), variant_cell_text(spec, values));
  } catch (const InputError& e) {
    // A value the cell refuses (a limit inverted by a scale, a coordinate out of bounds):
    // the variant's own fault, named by field.
    row.reason = "the variant is not a valid cell: " + (e.field().empty() ? "" : e.field() + ": ") + e.message();
    return done();
  }
  cell.planner.threads = planner_threads;
  const Plan plan = plan_with_checks(cell);
  const CheckVerdict verdict = check_verdict(cell, plan);
  row.planned = plan.status == PlanStatus::kSuccess && plan.timing.has_value();
  row.deployable = verdict.deployable;
  if (plan.timing) row.cycle_time = plan.timing->trajectory.duration();
  if (plan.collision.checked && std::isfinite(plan.collision.min_clearance.distance)) {
    row.min_clearance = plan.collision.min_clearance.distance;
    row.clearance_between = plan.collision.min_clearance.body_a + "/" + plan.collision.min_clearance.body_b;
  }
  row.clearance_met = row.planned;
  for (const ClosestApproach& a : plan.collision.closest_approaches) row.clearance_met = row.clearance_met && !a.contact.collision;
  row.required_clearance = cell.planner.collision.clearance;
  for (const JointMargin& m : verdict.joints) {
    auto worst = [](double& acc, double x) {
      if (std::isfinite(x)) acc = std::isfinite(acc) ? std::max(acc, x) : x;
    };
    worst(row.peak_torque_ratio, m.torque_ratio);
    worst(row.peak_velocity_ratio, m.velocity_ratio);
    const double margin = std::min(m.to_lower, m.to_upper);
    if (std::isfinite(margin)) row.joint_margin = std::isfinite(row.joint_margin) ? std::min(row.joint_margin, margin) : margin;
  }
  row.inserted_points = plan.insertions;
  for (const std::string& r : verdict.reasons) row.reason += (row.reason.empty() ? "" : "; ") + r;
  if (!row.deployable && row.reason.empty()) row.reason = "not deployable";
  return done();
}

Json row_to_json(const SweepSpec& spec, const SweepRow& row) {
  Json j;
  j["variant"] = row.variant;
  Json params = Json::object();
  for (std::size_t d = 0; d < spec.parameters.size(); ++d) params[spec.parameters[d].name] = row.values[d];
  j["parameters"] = params;
  j["planned"] = row.planned;
  j["deployable"] = row.deployable;
  j["cycle_time"] = number_or_null(row.cycle_time);
  j["min_clearance"] = number_or_null(row.min_clearance);
  j["required_clearance"] = number_or_null(row.required_clearance);
  j["clearance_met"] = row.clearance_met;
  j["clearance_between"] = row.clearance_between;
  j["peak_torque_ratio"] = number_or_null(row.peak_torque_ratio);
  j["peak_velocity_ratio"] = number_or_null(row.peak_velocity_ratio);
  j["joint_margin"] = number_or_null(row.joint_margin);
  j["inserted_points"] = row.inserted_points;
  j["reason"] = row.reason;
  j["plan_ms"] = row.plan_ms;
  return j;
}

std::string row_to_json_line(const SweepSpec& spec, const SweepRow& row) { return row_to_json(spec, row).dump() + "\n"; }

namespace {
SweepRow parse_row(const SweepSpec& spec, const std::string& line, const std::string& where);
}

SweepRow row_from_json_line(const SweepSpec& spec, const std::string& line, const std::string& where) {
  SweepRow row = parse_row(spec, line, where);
  // A shard file is read as carefully as a cell: ranges, and what a verdict implies.
  auto bad = [&](const std::string& field, const std::string& message) -> void {
    throw InputError(where, 0, field, message + " (variant " + std::to_string(row.variant) + ")");
  };
  auto in_range = [&](double x, const char* field, double lo, double hi) {
    if (!std::isnan(x) && !(x >= lo && x <= hi)) bad(field, "must be between " + format_number(lo) + " and " + format_number(hi));
  };
  in_range(row.cycle_time, "cycle_time", 0, 1e6);
  in_range(row.min_clearance, "min_clearance", 0, 1e3);
  in_range(row.required_clearance, "required_clearance", 0, 1);
  in_range(row.peak_torque_ratio, "peak_torque_ratio", 0, 1e9);
  in_range(row.peak_velocity_ratio, "peak_velocity_ratio", 0, 1e9);
  in_range(row.joint_margin, "joint_margin", -1e3, 1e3);
  if (!(row.plan_ms >= 0 && row.plan_ms <= 1e9)) bad("plan_ms", "must be between 0 and 1e9");
  if (row.inserted_points < 0 || row.inserted_points > 1000000) bad("inserted_points", "must be between 0 and 1000000");
  if (row.reason.size() > 4096 || row.clearance_between.size() > 4096) bad("reason", "longer than 4096 characters");
  if (row.deployable) {
    if (!row.planned) bad("deployable", "a deployable variant must have been planned");
    if (!(std::isfinite(row.cycle_time) && row.cycle_time > 0)) bad("deployable", "a deployable variant must have a finite cycle time");
  }
  return row;
}

namespace {
SweepRow parse_row(const SweepSpec& spec, const std::string& line, const std::string& where) {
  try {
    const Json j = Json::parse(line);
    SweepRow row;
    row.variant = j.at("variant").get<std::size_t>();
    for (const SweepParameter& p : spec.parameters) row.values.push_back(j.at("parameters").at(p.name).get<double>());
    row.planned = j.at("planned").get<bool>();
    row.deployable = j.at("deployable").get<bool>();
    row.cycle_time = number_from(j, "cycle_time");
    row.min_clearance = number_from(j, "min_clearance");
    row.required_clearance = number_from(j, "required_clearance");
    row.clearance_met = j.at("clearance_met").get<bool>();
    row.clearance_between = j.at("clearance_between").get<std::string>();
    row.peak_torque_ratio = number_from(j, "peak_torque_ratio");
    row.peak_velocity_ratio = number_from(j, "peak_velocity_ratio");
    row.joint_margin = number_from(j, "joint_margin");
    row.inserted_points = j.at("inserted_points").get<int>();
    row.reason = j.at("reason").get<std::string>();
    row.plan_ms = j.at("plan_ms").get<double>();
    return row;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where, 0, "", std::string("not a row of this sweep: ") + e.what());
  }
}
}  // namespace

std::string results_csv(const SweepSpec& spec, const std::vector<SweepRow>& rows) {
  std::string out;
  for (const SweepParameter& p : spec.parameters) out += p.name + ",";
  out += "variant,deployable,cycle_time,min_clearance,required_clearance,clearance_met,clearance_between,peak_torque_ratio,"
         "peak_velocity_ratio,joint_margin,inserted_points,reason,plan_ms\n";
  for (const SweepRow& r : rows) {
    for (double v : r.values) out += format_number(v) + ",";
    out += std::to_string(r.variant) + "," + (r.deployable ? "true" : "false") + "," + csv_number(r.cycle_time) + "," +
           csv_number(r.min_clearance) + "," + csv_number(r.required_clearance) + "," + (r.clearance_met ? "true" : "false") +
           "," + csv_field(r.clearance_between) + "," + csv_number(r.peak_torque_ratio) + "," +
           csv_number(r.peak_velocity_ratio) + "," + csv_number(r.joint_margin) + "," + std::to_string(r.inserted_points) + "," +
           csv_field(r.reason) + "," + format_number(std::round(r.plan_ms * 1000) / 1000) + "\n";
  }
  return out;
}

std::optional<std::size_t> best_row(const std::vector<SweepRow>& rows) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].deployable || !rows[i].clearance_met || !std::isfinite(rows[i].cycle_time)) continue;
    if (!best || rows[i].cycle_time < rows[*best].cycle_time ||
        (rows[i].cycle_time == rows[*best].cycle_time && rows[i].variant < rows[*best].variant)) {
      best = i;
    }
  }
  return best;
}

std::vector<std::size_t> pareto_front(const std::vector<SweepRow>& rows) {
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].deployable && std::isfinite(rows[i].cycle_time) && std::isfinite(rows[i].min_clearance)) candidates.push_back(i);
  }
  std::vector<std::size_t> front;
  for (std::size_t i : candidates) {
    bool dominated = false;
    for (std::size_t k : candidates) {
      const SweepRow &a = rows[k], &b = rows[i];
      if (a.cycle_time <= b.cycle_time && a.min_clearance >= b.min_clearance &&
          (a.cycle_time < b.cycle_time || a.min_clearance > b.min_clearance)) {
        dominated = true;
        break;
      }
    }
    if (!dominated) front.push_back(i);
  }
  std::stable_sort(front.begin(), front.end(), [&](std::size_t a, std::size_t b) { return rows[a].cycle_time < rows[b].cycle_time; });
  return front;
}

std::vector<Shard> sweep_shards(const SweepSpec& spec, std::size_t variants) {
  std::vector<Shard> shards;
  const std::size_t size = static_cast<std::size_t>(spec.shard_size);
  for (std::size_t first = 0; first < variants; first += size) {
    shards.push_back({static_cast<int>(shards.size()), first, std::min(variants, first + size)});
  }
  return shards;
}

void prepare_sweep_folder(const SweepSpec& spec, std::size_t variants, const std::string& dir) {
  const fs::path d(dir);
  std::error_code ec;
  if (d.empty() || fs::absolute(d, ec).lexically_normal() == fs::absolute(d, ec).root_path()) {
    throw InputError("", 0, "--out", "'" + dir + "' is not a folder a sweep can write to");
  }
  const fs::path state = d / "sweep.json";
  Json j;
  j["cellplan_sweep_folder"] = 1;
  j["sweep"] = spec.file;
  j["fingerprint"] = spec.fingerprint;
  j["variants"] = variants;
  j["shard_size"] = spec.shard_size;
  j["shards"] = sweep_shards(spec, variants).size();
  if (fs::exists(d, ec)) {
    if (!fs::is_directory(d, ec)) throw InputError("", 0, "--out", "'" + dir + "' is a file, not a folder");
    if (fs::exists(state, ec)) {
      Json old;
      try {
        old = Json::parse(read_input_file(state.string(), 1 << 20, "sweep state"));
      } catch (const nlohmann::json::exception&) {
        throw InputError(state.string(), 0, "", "not a sweep folder's state file");
      }
      if (old.value("fingerprint", "") != spec.fingerprint || old.value("shard_size", 0) != spec.shard_size) {
        throw InputError("", 0, "--out", "'" + dir + "' holds another sweep (" + old.value("sweep", std::string("?")) +
                                             ", or this one before its sweep file or base cell changed); give a new folder "
                                             "or remove it");
      }
      return;
    }
    if (!fs::is_empty(d, ec)) throw InputError("", 0, "--out", "'" + dir + "' is not empty and not a sweep folder (no sweep.json)");
  }
  fs::create_directories(d / "shards", ec);
  if (ec) throw InputError("", 0, "--out", "cannot create '" + dir + "': " + ec.message());
  write_file_atomically(state.string(), j.dump(2) + "\n");
}

std::string recorded_sweep_file(const std::string& dir) {
  const fs::path state = fs::path(dir) / "sweep.json";
  std::error_code ec;
  if (!fs::is_regular_file(state, ec)) throw InputError("", 0, "--merge", "'" + dir + "' is not a sweep folder (no sweep.json)");
  try {
    return Json::parse(read_input_file(state.string(), 1 << 20, "sweep state")).at("sweep").get<std::string>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(state.string(), 0, "", "not a sweep folder's state file");
  }
}

std::vector<Shard> missing_shards(const std::vector<Shard>& shards, const std::string& dir) {
  std::vector<Shard> out;
  std::error_code ec;
  for (const Shard& s : shards) {
    if (!fs::is_regular_file(shard_file(dir, s.index), ec)) out.push_back(s);
  }
  return out;
}

void run_shards(const SweepSpec& spec, const std::vector<std::vector<double>>& variants, const std::vector<Shard>& shards,
                const std::string& dir, int jobs, const std::function<void(const SweepProgress&)>& progress) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "shards", ec);
  // The work: every variant of the given shards, in order; each thread takes the next.
  std::vector<std::pair<std::size_t, std::size_t>> work;  // (shard position, variant)
  for (std::size_t s = 0; s < shards.size(); ++s) {
    for (std::size_t v = shards[s].first; v < shards[s].last; ++v) work.emplace_back(s, v);
  }
  const int threads = std::max(1, std::min<int>(jobs, static_cast<int>(work.size())));
  // The cores not used by the sweep's threads go to each plan's own proposals.
  const int inner = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / threads);
  std::vector<std::vector<SweepRow>> rows(shards.size());
  std::vector<std::size_t> left(shards.size());
  for (std::size_t s = 0; s < shards.size(); ++s) {
    rows[s].resize(shards[s].last - shards[s].first);
    left[s] = rows[s].size();
  }
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  SweepProgress status;
  status.total = work.size();
  std::exception_ptr failure;
  const auto t0 = std::chrono::steady_clock::now();
  // Test seam: CELLPLAN_SWEEP_ABORT_AFTER=N ends the process abruptly after N shard files
  // (as a kill would), to test that a rerun resumes.
  const char* abort_env = std::getenv("CELLPLAN_SWEEP_ABORT_AFTER");
  const long abort_after = abort_env ? std::strtol(abort_env, nullptr, 10) : -1;
  long written = 0;
  auto worker = [&]() {
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= work.size()) return;
      {
        const std::lock_guard<std::mutex> lock(mutex);
        if (failure) return;
      }
      const auto [s, v] = work[k];
      SweepRow row;
      try {
        row = evaluate_variant(spec, v, variants[v], inner);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        return;
      }
      const std::lock_guard<std::mutex> lock(mutex);
      rows[s][v - shards[s].first] = row;
      ++status.done;
      status.deployable += row.deployable ? 1 : 0;
      status.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (--left[s] == 0) {
        std::string text;
        for (const SweepRow& r : rows[s]) text += row_to_json_line(spec, r);
        write_file_atomically(shard_file(dir, shards[s].index), text);
        if (abort_after >= 0 && ++written >= abort_after) std::_Exit(137);
      }
      if (progress) progress(status);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

SweepResult merge_sweep(const SweepSpec& spec, const std::vector<std::vector<double>>& variants, const std::string& dir) {
  SweepResult result;
  const std::vector<Shard> shards = sweep_shards(spec, variants.size());
  result.missing = missing_shards(shards, dir);
  if (!result.missing.empty()) return result;
  std::vector<std::pair<int, int>> origin;  // (shard, line) of each row, for messages
  for (const Shard& s : shards) {
    const std::string file = shard_file(dir, s.index);
    std::istringstream in(read_input_file(file, std::size_t{1} << 30, "shard file"));
    std::string line;
    std::size_t expected = s.first;
    int line_number = 0;
    while (std::getline(in, line)) {
      ++line_number;
      if (line.empty()) continue;
      SweepRow row = row_from_json_line(spec, line, file + ":" + std::to_string(line_number));
      if (row.variant != expected || expected >= s.last) {
        throw InputError(file, line_number, "variant", "expected the row of variant " + std::to_string(expected));
      }
      if (row.values != variants[row.variant]) {
        throw InputError(file, line_number, "parameters", "are not the sweep's values of variant " + std::to_string(expected));
      }
      row.values = variants[row.variant];
      result.rows.push_back(std::move(row));
      origin.emplace_back(s.index, line_number);
      ++expected;
    }
    if (expected != s.last) throw InputError(file, 0, "", "the shard ends before variant " + std::to_string(expected));
  }
  // Everything is computed before anything in DIR is rewritten: a refused merge leaves the
  // folder as it was.
  std::string jsonl;
  for (const SweepRow& r : result.rows) jsonl += row_to_json_line(spec, r);
  result.best = best_row(result.rows);
  std::string link, best_text;
  std::optional<OutputFolder> best_out;
  const std::string best_file = (fs::path(dir) / "best.yaml").string();
  if (result.best) {
    const SweepRow& b = result.rows[*result.best];
    std::ostringstream head;
    head << "# The fastest deployable variant (" << b.variant << ") of the sweep " << spec.file << ":\n#  ";
    for (std::size_t d = 0; d < spec.parameters.size(); ++d) head << " " << spec.parameters[d].name << " = " << format_number(b.values[d]);
    head << "; cycle time " << format_number(b.cycle_time) << " s\n";
    best_text = head.str() + variant_cell_text(spec, b.values, dir);
    // The full outputs and report of the best layout, planned from the text to be written.
    const Cell cell = load_cell_text(best_file, best_text);
    const Plan plan = plan_with_checks(cell);
    if (!(plan.status == PlanStatus::kSuccess && plan.timing && plan.timing->trajectory.duration() == b.cycle_time)) {
      // The same cell and seed give the same plan, bit for bit: the shard's row is not
      // what this sweep computes (edited, or of another build).
      const auto [shard, line] = origin[*result.best];
      result.refused = "shard " + std::to_string(shard) + " (" + shard_file(dir, shard) + ":" + std::to_string(line) + ") says variant " +
                       std::to_string(b.variant) + " is deployable in " + format_number(b.cycle_time) +
                       " s, but re-planned it gives " +
                       (plan.timing && plan.status == PlanStatus::kSuccess ? format_number(plan.timing->trajectory.duration()) + " s"
                                                                            : std::string("status ") + to_string(plan.status)) +
                       ": nothing merged (plan that shard again: remove its file and run the sweep)";
      return result;
    }
    best_out.emplace((fs::path(dir) / "best").string());
    add_plan_outputs(*best_out, cell, plan);
    link = "best/report.html";
  }
  const std::string csv = results_csv(spec, result.rows), html = sweep_html(spec, result.rows, link);
  if (best_out) {
    best_out->commit();
    write_file_atomically(best_file, best_text);
  } else {
    std::error_code ec;
    fs::remove(best_file, ec);
  }
  write_file_atomically((fs::path(dir) / "results.jsonl").string(), jsonl);
  write_file_atomically((fs::path(dir) / "results.csv").string(), csv);
  write_file_atomically((fs::path(dir) / "sweep.html").string(), html);
  return result;
}

}  // namespace cellplan
