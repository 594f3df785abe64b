// Sweep files (`cellplan_sweep: 1`, docs/sweep.md) and the variants they describe: each
// parameter names numbers of the base cell by path, and a variant is the base cell with
// those numbers replaced, offset or scaled.
#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "cellplan/cell_loader.h"
#include "cellplan/error.h"
#include "cellplan/fingerprint.h"
#include "cellplan/json.h"
#include "cellplan/random.h"
#include "cellplan/resource_limits.h"
#include "cellplan/sweep.h"

namespace cellplan {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxSweepFileBytes = 1 << 20;
constexpr long long kHardMaxVariants = 10000000;  // a cap on the cap: 10⁷ rows

// ---- paths into the cell ---------------------------------------------------------------

/// One step of a path: a map key, then selectors ([3] an index, [tray] the element
/// whose name or label is tray).
struct PathStep {
  std::string key;
  std::vector<std::string> selectors;
};

std::vector<PathStep> parse_path(const std::string& path) {
  std::vector<PathStep> steps;
  std::size_t i = 0;
  auto fail = [&](const std::string& why) {
    throw std::invalid_argument("'" + path + "' is not a path (" + why + "); expected keys joined by '.', each "
                                "with optional [index] or [name], e.g. objects[tray].pose.xyz[0]");
  };
  while (i < path.size()) {
    PathStep s;
    while (i < path.size() && (std::isalnum(static_cast<unsigned char>(path[i])) || path[i] == '_')) s.key += path[i++];
    if (s.key.empty()) fail("a key is empty at character " + std::to_string(i + 1));
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) fail("'[' without ']'");
      std::string sel = path.substr(i + 1, close - i - 1);
      if (sel.empty()) fail("empty []");
      s.selectors.push_back(sel);
      i = close + 1;
    }
    steps.push_back(s);
    if (i < path.size()) {
      if (path[i] != '.') fail(std::string("unexpected '") + path[i] + "'");
      ++i;
      if (i == path.size()) fail("it ends with '.'");
    }
  }
  if (steps.empty()) fail("it is empty");
  return steps;
}

bool is_index(const std::string& s) {
  return !s.empty() && s.size() < 10 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/// The node a path names, rebound step by step (Node::reset: assigning would overwrite).
/// Never creates a key. Throws std::invalid_argument saying where the path leaves the cell.
YAML::Node resolve(const YAML::Node& root, const std::string& path) {
  YAML::Node at;
  at.reset(root);
  std::string walked;
  for (const PathStep& step : parse_path(path)) {
    if (!at.IsMap()) throw std::invalid_argument("'" + walked + "' in the cell is not a map, so it has no '" + step.key + "'");
    YAML::Node next;
    bool found = false;
    for (auto it = at.begin(); it != at.end(); ++it) {
      if (it->first.Scalar() == step.key) {
        next.reset(it->second);
        found = true;
        break;
      }
    }
    walked += (walked.empty() ? "" : ".") + step.key;
    if (!found) throw std::invalid_argument("the cell has no '" + walked + "'");
    at.reset(next);
    for (const std::string& sel : step.selectors) {
      if (!at.IsSequence()) throw std::invalid_argument("'" + walked + "' in the cell is not a list, so [" + sel + "] selects nothing");
      if (is_index(sel)) {
        const std::size_t k = std::stoul(sel);
        if (k >= at.size()) {
          throw std::invalid_argument("'" + walked + "' has " + std::to_string(at.size()) + " entries, so [" + sel + "] is past its end");
        }
        YAML::Node e = at[k];
        at.reset(e);
      } else {
        bool hit = false;
        for (std::size_t k = 0; k < at.size(); ++k) {
          const YAML::Node e = at[k];
          if (!e.IsMap()) continue;
          for (const char* id : {"name", "label"}) {
            const YAML::Node n = e[id];
            if (n && n.IsScalar() && n.Scalar() == sel) hit = true;
          }
          if (hit) {
            YAML::Node m = at[k];
            at.reset(m);
            break;
          }
        }
        if (!hit) throw std::invalid_argument("'" + walked + "' has no entry named '" + sel + "'");
      }
      walked += "[" + sel + "]";
    }
  }
  return at;
}

bool parse_double(const std::string& s, double& x) {
  if (s.empty()) return false;
  char* end = nullptr;
  x = std::strtod(s.c_str(), &end);
  return *end == '\0' && std::isfinite(x);
}

/// The numbers a mode may change at a node: one scalar (set, offset), or a scalar or a
/// list of scalars (scale). Throws std::invalid_argument.
std::vector<YAML::Node> numbers_at(const YAML::Node& node, SweepMode mode, const std::string& path) {
  std::vector<YAML::Node> out;
  auto number = [&](const YAML::Node& n) {
    double x;
    if (!n.IsScalar() || !parse_double(n.Scalar(), x)) {
      throw std::invalid_argument("'" + path + "' in the cell is " + (n.IsScalar() ? "'" + n.Scalar() + "'" : std::string("not a number")) +
                                  (mode == SweepMode::kScale ? ", not a number or a list of numbers" : ", not a number"));
    }
    YAML::Node r;
    r.reset(n);
    out.push_back(r);
  };
  if (node.IsSequence() && mode == SweepMode::kScale) {
    for (std::size_t k = 0; k < node.size(); ++k) number(node[k]);
    if (out.empty()) throw std::invalid_argument("'" + path + "' in the cell is an empty list");
  } else {
    number(node);
  }
  return out;
}

/// Relative file names (robot.urdf, robot.packages, every mesh) re-expressed relative
/// to `folder`, or made absolute when it is empty.
void rebase_files(YAML::Node node, const fs::path& from, const std::string& folder, bool file_key = false) {
  auto rebase = [&](YAML::Node n) {
    if (!n.IsScalar()) return;
    const fs::path p(n.Scalar());
    if (!p.is_relative()) return;
    const fs::path abs = (from / p).lexically_normal();
    const fs::path base = folder.empty() ? fs::path() : fs::absolute(folder).lexically_normal();
    // Relative when the two share a folder below the root; else absolute (no ../../..).
    auto top = [](const fs::path& x) { return std::distance(x.begin(), x.end()) >= 2 ? *std::next(x.begin()) : fs::path(); };
    const bool near = !base.empty() && !top(base).empty() && top(abs) == top(base);
    n = near ? abs.lexically_relative(base).string() : abs.string();
  };
  if (file_key) {
    rebase(node);
    return;
  }
  if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : "";
      if (key == "urdf" || key == "mesh") {
        rebase(it->second);
      } else if (key == "packages" && it->second.IsMap()) {
        for (auto pk = it->second.begin(); pk != it->second.end(); ++pk) rebase(pk->second);
      } else {
        rebase_files(it->second, from, folder);
      }
    }
  } else if (node.IsSequence()) {
    for (std::size_t k = 0; k < node.size(); ++k) rebase_files(node[k], from, folder);
  }
}


// ---- the sweep file ------------------------------------------------------------------

class SweepReader {
 public:
  explicit SweepReader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& message) const {
    const int line = node.IsDefined() && node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw InputError(path_, line, field, message);
  }

  void check_keys(const YAML::Node& node, const std::string& field, const std::set<std::string>& allowed) const {
    if (!node.IsMap()) fail(node, field, "expected a map");
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (!allowed.count(key)) {
        std::string list;
        for (const std::string& k : allowed) list += (list.empty() ? "" : ", ") + k;
        fail(it->first, field.empty() ? key : field + "." + key, "unknown key (expected one of: " + list + ")");
      }
    }
  }

  double number(const YAML::Node& node, const std::string& field) const {
    double x;
    if (!node.IsScalar() || !parse_double(node.Scalar(), x)) fail(node, field, "expected a finite number");
    return x;
  }

  long long integer(const YAML::Node& node, const std::string& field, long long lo, long long hi) const {
    const std::string s = node.IsScalar() ? node.Scalar() : "";
    char* end = nullptr;
    errno = 0;
    const long long v = s.empty() ? 0 : std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || *end || errno == ERANGE) fail(node, field, "expected an integer");
    if (v < lo || v > hi) fail(node, field, "must be from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " + s);
    return v;
  }

  std::string text(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar() || node.Scalar().empty()) fail(node, field, "expected a non-empty string");
    return node.Scalar();
  }

  SweepSpec read() {
    SweepSpec spec;
    const std::string sweep_text = read_input_file(path_, kMaxSweepFileBytes, "sweep file");
    YAML::Node root;
    try {
      root = YAML::Load(sweep_text);
    } catch (const YAML::Exception& e) {
      throw InputError(path_, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "malformed YAML: " + e.msg);
    }
    if (!root.IsMap()) fail(root, "", "expected a map with cellplan_sweep, cell and parameters");
    check_keys(root, "", {"cellplan_sweep", "cell", "sampling", "samples", "seed", "parameters", "shard_size",
                          "max_variants", "slurm"});
    if (!root["cellplan_sweep"]) fail(root, "cellplan_sweep", "missing (the schema version: cellplan_sweep: 1)");
    if (integer(root["cellplan_sweep"], "cellplan_sweep", 0, 1000) != 1) {
      fail(root["cellplan_sweep"], "cellplan_sweep", "unsupported version; this cellplan reads version 1");
    }
    std::error_code ec;
    spec.file = fs::absolute(path_, ec).lexically_normal().string();
    if (!root["cell"]) fail(root, "cell", "missing (the base cell file)");
    fs::path cell(text(root["cell"], "cell"));
    if (cell.is_relative()) cell = fs::path(spec.file).parent_path() / cell;
    spec.cell_file = cell.lexically_normal().string();
    if (!fs::is_regular_file(cell, ec)) fail(root["cell"], "cell", "cell file not found: " + spec.cell_file);
    spec.cell_text = read_input_file(spec.cell_file, kMaxSweepFileBytes * 4, "cell file");
    (void)load_cell_text(spec.cell_file, spec.cell_text);  // the base cell's own errors name it
    const YAML::Node base = YAML::Load(spec.cell_text);

    if (root["sampling"]) {
      const std::string s = text(root["sampling"], "sampling");
      if (s == "grid") spec.sampling = SweepSampling::kGrid;
      else if (s == "lhs") spec.sampling = SweepSampling::kLatinHypercube;
      else if (s == "sobol") spec.sampling = SweepSampling::kSobol;
      else fail(root["sampling"], "sampling", "expected grid, lhs or sobol, got " + excerpt(s));
    }
    if (root["max_variants"]) spec.max_variants = integer(root["max_variants"], "max_variants", 1, kHardMaxVariants);
    if (spec.sampling == SweepSampling::kGrid) {
      if (root["samples"]) fail(root["samples"], "samples", "only for lhs and sobol sampling (a grid has its values)");
    } else {
      if (!root["samples"]) fail(root, "samples", "missing (how many variants lhs or sobol draws)");
      spec.samples = static_cast<int>(integer(root["samples"], "samples", 1, kHardMaxVariants));
      if (spec.samples > spec.max_variants) {
        fail(root["samples"], "samples", std::to_string(spec.samples) + " variants, over max_variants = " + std::to_string(spec.max_variants));
      }
    }
    if (root["seed"]) spec.seed = static_cast<std::uint64_t>(integer(root["seed"], "seed", 0, 9223372036854775807ll));
    if (root["shard_size"]) spec.shard_size = static_cast<int>(integer(root["shard_size"], "shard_size", 1, 100000));

    const YAML::Node params = root["parameters"];
    if (!params) fail(root, "parameters", "missing (the varied numbers of the cell)");
    if (!params.IsSequence() || params.size() == 0) fail(params, "parameters", "expected a non-empty list");
    std::set<std::string> names;
    for (std::size_t k = 0; k < params.size(); ++k) {
      const std::string f = "parameters[" + std::to_string(k) + "]";
      spec.parameters.push_back(parameter(params[k], f, spec.sampling, base));
      if (!names.insert(spec.parameters.back().name).second) {
        fail(params[k]["name"], f + ".name", "'" + spec.parameters.back().name + "' is the name of an earlier parameter");
      }
    }
    if (spec.sampling == SweepSampling::kSobol && spec.parameters.size() > static_cast<std::size_t>(kMaxSobolDimensions)) {
      fail(params, "parameters", "sobol sampling takes at most " + std::to_string(kMaxSobolDimensions) + " parameters, got " +
                                     std::to_string(spec.parameters.size()) + " (use lhs)");
    }
    if (spec.sampling == SweepSampling::kGrid) {
      long long count = 1;
      for (const SweepParameter& p : spec.parameters) {
        count *= static_cast<long long>(p.values.size());
        if (count > spec.max_variants) {
          fail(params, "parameters", "the grid has more than max_variants = " + std::to_string(spec.max_variants) +
                                         " variants (raise max_variants, or sample with lhs or sobol)");
        }
      }
    }
    if (root["slurm"]) spec.slurm = slurm(root["slurm"]);
    spec.fingerprint = fnv1a_hex(sweep_text + '\0' + spec.cell_text);
    return spec;
  }

 private:
  SweepParameter parameter(const YAML::Node& node, const std::string& f, SweepSampling sampling, const YAML::Node& base) const {
    check_keys(node, f, {"name", "path", "paths", "mode", "values", "range", "steps"});
    SweepParameter p;
    p.line = node.Mark().line + 1;
    if (!node["name"]) fail(node, f + ".name", "missing");
    p.name = text(node["name"], f + ".name");
    for (char c : p.name) {
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) {
        fail(node["name"], f + ".name", "'" + p.name + "': use letters, digits, _ and - (it is a column name)");
      }
    }
    if (node["mode"]) {
      const std::string m = text(node["mode"], f + ".mode");
      if (m == "set") p.mode = SweepMode::kSet;
      else if (m == "offset") p.mode = SweepMode::kOffset;
      else if (m == "scale") p.mode = SweepMode::kScale;
      else fail(node["mode"], f + ".mode", "expected set, offset or scale, got " + excerpt(m));
    }
    if (node["path"] && node["paths"]) fail(node, f, "give path or paths, not both");
    if (node["path"]) {
      p.paths.push_back(text(node["path"], f + ".path"));
    } else if (node["paths"]) {
      const YAML::Node ps = node["paths"];
      if (!ps.IsSequence() || ps.size() == 0) fail(ps, f + ".paths", "expected a non-empty list of paths");
      for (std::size_t k = 0; k < ps.size(); ++k) p.paths.push_back(text(ps[k], f + ".paths[" + std::to_string(k) + "]"));
    } else {
      fail(node, f + ".path", "missing (the number of the cell this parameter varies)");
    }
    for (std::size_t k = 0; k < p.paths.size(); ++k) {
      const std::string pf = node["path"] ? f + ".path" : f + ".paths[" + std::to_string(k) + "]";
      const YAML::Node at = node["path"] ? node["path"] : node["paths"][k];
      try {
        numbers_at(resolve(base, p.paths[k]), p.mode, p.paths[k]);
      } catch (const std::invalid_argument& e) {
        fail(at, pf, std::string("unknown parameter: ") + e.what());
      }
    }
    if (node["values"] && node["range"]) fail(node, f, "give values or range, not both");
    if (node["values"]) {
      if (sampling != SweepSampling::kGrid) fail(node["values"], f + ".values", "lhs and sobol sample a range: give range: [lo, hi]");
      const YAML::Node v = node["values"];
      if (!v.IsSequence() || v.size() == 0) fail(v, f + ".values", "expected a non-empty list of numbers");
      for (std::size_t k = 0; k < v.size(); ++k) p.values.push_back(number(v[k], f + ".values[" + std::to_string(k) + "]"));
      if (node["steps"]) fail(node["steps"], f + ".steps", "steps go with range, not values");
      p.lo = *std::min_element(p.values.begin(), p.values.end());
      p.hi = *std::max_element(p.values.begin(), p.values.end());
    } else if (node["range"]) {
      const YAML::Node r = node["range"];
      if (!r.IsSequence() || r.size() != 2) fail(r, f + ".range", "expected [lo, hi]");
      p.lo = number(r[0], f + ".range[0]");
      p.hi = number(r[1], f + ".range[1]");
      if (!(p.lo < p.hi)) {
        fail(r, f + ".range", "empty range [" + format_number(p.lo) + ", " + format_number(p.hi) +
                                  "]: lo must be below hi (a single value: values: [x])");
      }
      if (sampling == SweepSampling::kGrid) {
        if (!node["steps"]) fail(node, f + ".steps", "missing (a grid range needs its number of steps, at least 2)");
        const int steps = static_cast<int>(integer(node["steps"], f + ".steps", 2, 100000));
        for (int s = 0; s < steps; ++s) {
          // The end points exactly; interior points evenly between, rounded to 12
          // significant digits so that 0.36..0.48 in 5 steps gives 0.45, not 0.44999999999999996.
          const double x = s == steps - 1 ? p.hi : p.lo + (p.hi - p.lo) * s / (steps - 1);
          char buf[32];
          std::snprintf(buf, sizeof buf, "%.12g", x);
          p.values.push_back(std::strtod(buf, nullptr));
        }
      } else if (node["steps"]) {
        fail(node["steps"], f + ".steps", "steps are for grid sampling");
      }
    } else {
      fail(node, f + ".values", "missing (values: [...] or range: [lo, hi])");
    }
    return p;
  }

  SlurmOptions slurm(const YAML::Node& node) const {
    const std::string f = "slurm";
    check_keys(node, f, {"partition", "time", "cpus_per_task", "options", "max_array_size"});
    SlurmOptions s;
    if (node["partition"]) s.partition = text(node["partition"], f + ".partition");
    if (node["time"]) s.time = text(node["time"], f + ".time");
    if (node["cpus_per_task"]) s.cpus_per_task = static_cast<int>(integer(node["cpus_per_task"], f + ".cpus_per_task", 1, 1024));
    if (node["max_array_size"]) s.max_array_size = static_cast<int>(integer(node["max_array_size"], f + ".max_array_size", 1, 4000001));
    if (node["options"]) {
      const YAML::Node o = node["options"];
      if (!o.IsSequence()) fail(o, f + ".options", "expected a list of sbatch options, e.g. [--mem=2G]");
      for (std::size_t k = 0; k < o.size(); ++k) {
        const std::string opt = text(o[k], f + ".options[" + std::to_string(k) + "]");
        if (opt.rfind("--", 0) != 0 || opt.find('\n') != std::string::npos) {
          fail(o[k], f + ".options[" + std::to_string(k) + "]", "expected an sbatch option starting with --, got " + excerpt(opt));
        }
        s.options.push_back(opt);
      }
    }
    return s;
  }

  std::string path_;
};

}  // namespace

SweepSpec load_sweep(const std::string& path) {
  try {
    return SweepReader(path).read();
  } catch (const fs::filesystem_error& e) {
    throw InputError(path, 0, "", std::string("file system error: ") + e.code().message());
  }
}

long long variant_count(const SweepSpec& spec) {
  if (spec.sampling != SweepSampling::kGrid) return spec.samples;
  long long n = 1;
  for (const SweepParameter& p : spec.parameters) n *= static_cast<long long>(p.values.size());
  return n;
}

std::vector<std::vector<double>> sweep_variants(const SweepSpec& spec) {
  const std::size_t dims = spec.parameters.size();
  const std::size_t count = static_cast<std::size_t>(variant_count(spec));
  std::vector<std::vector<double>> out(count, std::vector<double>(dims));
  if (spec.sampling == SweepSampling::kGrid) {
    for (std::size_t v = 0; v < count; ++v) {
      std::size_t rest = v;
      for (std::size_t d = dims; d-- > 0;) {  // the last parameter fastest
        const std::vector<double>& values = spec.parameters[d].values;
        out[v][d] = values[rest % values.size()];
        rest /= values.size();
      }
    }
    return out;
  }
  const std::vector<std::vector<double>> unit = spec.sampling == SweepSampling::kSobol
                                                    ? sobol_points(static_cast<int>(count), static_cast<int>(dims), spec.seed)
                                                    : latin_hypercube(static_cast<int>(count), static_cast<int>(dims), spec.seed);
  for (std::size_t v = 0; v < count; ++v) {
    for (std::size_t d = 0; d < dims; ++d) {
      const SweepParameter& p = spec.parameters[d];
      out[v][d] = p.lo + (p.hi - p.lo) * unit[v][d];
    }
  }
  return out;
}

std::string variant_cell_text(const SweepSpec& spec, const std::vector<double>& values, const std::string& folder) {
  YAML::Node cell = YAML::Load(spec.cell_text);
  for (std::size_t d = 0; d < spec.parameters.size(); ++d) {
    const SweepParameter& p = spec.parameters[d];
    for (const std::string& path : p.paths) {
      for (YAML::Node n : numbers_at(resolve(cell, path), p.mode, path)) {
        double x = 0;
        parse_double(n.Scalar(), x);
        const double y = p.mode == SweepMode::kSet ? values[d] : p.mode == SweepMode::kOffset ? x + values[d] : x * values[d];
        n = format_number(y);
      }
    }
  }
  rebase_files(cell, fs::path(spec.cell_file).parent_path(), folder);
  YAML::Emitter e;
  e << cell;
  return std::string(e.c_str()) + "\n";
}

// ---- sampling --------------------------------------------------------------------------

namespace {
/// Joe and Kuo (2008), new-joe-kuo-6.21201, dimensions 2..16: degree s, coefficients a,
/// initial direction numbers m_1..m_s.
struct SobolDirection {
  int s;
  unsigned a;
  unsigned m[6];
};
constexpr SobolDirection kSobol[kMaxSobolDimensions - 1] = {
    {1, 0, {1}},           {2, 1, {1, 3}},          {3, 1, {1, 3, 1}},         {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},  {4, 4, {1, 3, 5, 13}},   {5, 2, {1, 1, 5, 5, 17}},  {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}}, {5, 11, {1, 1, 5, 1, 1}}, {5, 13, {1, 1, 1, 3, 11}}, {5, 14, {1, 3, 5, 5, 31}},
    {6, 1, {1, 3, 3, 9, 7, 49}}, {6, 13, {1, 1, 1, 15, 21, 21}}, {6, 16, {1, 3, 1, 13, 27, 49}},
};
}  // namespace

std::vector<std::vector<double>> sobol_points(int count, int dims, std::uint64_t seed) {
  if (dims < 1 || dims > kMaxSobolDimensions) throw std::invalid_argument("sobol_points: 1 to 16 dimensions");
  constexpr int kBits = 32;
  std::vector<std::array<std::uint32_t, kBits>> v(static_cast<std::size_t>(dims));
  for (int d = 0; d < dims; ++d) {
    std::array<std::uint32_t, kBits>& V = v[static_cast<std::size_t>(d)];
    if (d == 0) {
      for (int i = 0; i < kBits; ++i) V[static_cast<std::size_t>(i)] = 1u << (kBits - 1 - i);
      continue;
    }
    const SobolDirection& dir = kSobol[d - 1];
    for (int i = 0; i < dir.s; ++i) V[static_cast<std::size_t>(i)] = dir.m[i] << (kBits - 1 - i);
    for (int i = dir.s; i < kBits; ++i) {
      std::uint32_t x = V[static_cast<std::size_t>(i - dir.s)] ^ (V[static_cast<std::size_t>(i - dir.s)] >> dir.s);
      for (int k = 1; k < dir.s; ++k) {
        if ((dir.a >> (dir.s - 1 - k)) & 1u) x ^= V[static_cast<std::size_t>(i - k)];
      }
      V[static_cast<std::size_t>(i)] = x;
    }
  }
  // A digital shift per dimension from the seed: still a (t, s)-sequence, no longer
  // starting at the corner 0.
  Rng rng(derive_seed(seed, seed_stream::kSobolShift));
  std::vector<std::uint32_t> shift(static_cast<std::size_t>(dims));
  for (std::uint32_t& s : shift) s = static_cast<std::uint32_t>(rng.next() >> 32);
  std::vector<std::vector<double>> out(static_cast<std::size_t>(count), std::vector<double>(static_cast<std::size_t>(dims)));
  for (int n = 0; n < count; ++n) {
    for (int d = 0; d < dims; ++d) {
      std::uint32_t x = shift[static_cast<std::size_t>(d)];
      for (int b = 0; b < kBits; ++b) {
        if ((static_cast<std::uint32_t>(n) >> b) & 1u) x ^= v[static_cast<std::size_t>(d)][static_cast<std::size_t>(b)];
      }
      out[static_cast<std::size_t>(n)][static_cast<std::size_t>(d)] = x * 0x1.0p-32;
    }
  }
  return out;
}

std::vector<std::vector<double>> latin_hypercube(int count, int dims, std::uint64_t seed) {
  std::vector<std::vector<double>> out(static_cast<std::size_t>(count), std::vector<double>(static_cast<std::size_t>(dims)));
  for (int d = 0; d < dims; ++d) {
    Rng rng(derive_seed(seed, seed_stream::hypercube_dimension(d)));
    std::vector<int> strata(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) strata[static_cast<std::size_t>(i)] = i;
    for (int i = count - 1; i > 0; --i) {  // Fisher-Yates with our own draws (std::shuffle is not portable)
      const int j = static_cast<int>(rng.next() % static_cast<std::uint64_t>(i + 1));
      std::swap(strata[static_cast<std::size_t>(i)], strata[static_cast<std::size_t>(j)]);
    }
    for (int i = 0; i < count; ++i) {
      out[static_cast<std::size_t>(i)][static_cast<std::size_t>(d)] = (strata[static_cast<std::size_t>(i)] + rng.uniform()) / count;
    }
  }
  return out;
}

}  // namespace cellplan
