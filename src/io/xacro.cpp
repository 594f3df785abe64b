#include "cellplan/xacro.h"

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <nlohmann/json.hpp>

#include "cellplan/atomic_file.h"
#include "cellplan/disk_cache.h"
#include "cellplan/error.h"
#include "cellplan/fingerprint.h"
#include "cellplan/resource_limits.h"
#include "cellplan/subprocess.h"

#ifndef CELLPLAN_XACRO_SCRIPT
#define CELLPLAN_XACRO_SCRIPT "scripts/xacro/expand.mjs"
#endif

namespace cellplan {
namespace {

namespace fs = std::filesystem;

// A maker's description expands in well under a second; a minute means a loop.
constexpr double kXacroTimeout = 60.0;

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

std::string absolute(const std::string& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  return (ec ? fs::path(p) : a).lexically_normal().string();
}

/// ROS's own xacro, where CELLPLAN_XACRO names it: it resolves $(find) itself.
ExpandedDescription expand_with_program(const std::string& program, const std::string& path, const XacroArgs& args) {
  std::vector<std::string> argv{program, path};
  for (const auto& [k, v] : args) argv.push_back(k + ":=" + v);
  const ProgramRun r = run_program(argv, "", kXacroTimeout);
  if (r.status != 0) {
    throw InputError(path, 0, "xacro",
                     (r.status == 127 ? "cannot run " + program + " (CELLPLAN_XACRO): " : program + " failed: ") +
                         excerpt(r.errors.empty() ? r.output : r.errors, 2000));
  }
  return {r.output, {absolute(path)}};
}

/// A file's content (read_input_file's cap for a URDF), or nullopt when it cannot be
/// read: the cache names the files, and a cache entry that cannot be checked is not used.
std::optional<std::string> contents(const std::string& path) {
  try {
    return read_input_file(path, kMaxUrdfBytes, "file");
  } catch (const InputError&) {
    return std::nullopt;
  }
}

constexpr char kCacheVersion[] = "cellplan-xacro-1";

/// The cache entry of a request: named by a hash of the request and of the expander (its
/// script and the npm packages' lock), so another xacro-parser is another key.
std::string cache_entry(const std::string& cache_dir, const nlohmann::json& request, const std::string& script) {
  std::string key = std::string(kCacheVersion) + request.dump();
  for (const std::string& f : {script, (fs::path(script).parent_path() / "package-lock.json").string()}) {
    key += '\0' + contents(f).value_or("");
  }
  return cache_dir + "/xacro/" + fnv1a_hex(key) + ".json";
}

/// The cached expansion, when the entry is whole and every file it read still has the
/// content it had.
std::optional<ExpandedDescription> cached_expansion(const std::string& entry) {
  const std::optional<std::string> text = contents(entry);
  if (!text) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(*text);
    if (j.value("version", std::string()) != kCacheVersion) return std::nullopt;
    ExpandedDescription out;
    out.text = j.at("urdf").get<std::string>();
    for (const nlohmann::json& f : j.at("files")) {
      const std::string path = f.at("path").get<std::string>();
      const std::optional<std::string> now = contents(path);
      if (!now || fnv1a_hex(*now) != f.at("hash").get<std::string>()) return std::nullopt;
      out.files.push_back(path);
    }
    if (out.files.empty()) return std::nullopt;
    out.from_cache = true;
    return out;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;  // damaged: expanded anew
  }
}

void store_expansion(const std::string& entry, const ExpandedDescription& d) {
  nlohmann::json j;
  j["version"] = kCacheVersion;
  j["urdf"] = d.text;
  j["files"] = nlohmann::json::array();
  for (const std::string& path : d.files) {
    const std::optional<std::string> now = contents(path);
    if (!now) return;  // gone since: nothing to vouch for
    j["files"].push_back({{"path", path}, {"hash", fnv1a_hex(*now)}});
  }
  try {
    if (make_folders(fs::path(entry).parent_path().string())) write_file_atomically(entry, j.dump(), "xacro cache");
  } catch (const std::exception&) {
    // A cache that cannot be written costs time, never correctness.
  }
}

}  // namespace

bool is_xacro(const std::string& path) { return ends_with(path, ".xacro"); }

ExpandedDescription expand_xacro(const std::string& path, const XacroArgs& args, const PackagePaths& packages,
                                 const std::vector<std::string>& folders) {
  if (const char* program = std::getenv("CELLPLAN_XACRO"); program && *program) return expand_with_program(program, path, args);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path, 0, "robot.urdf", "xacro file not found");
  const std::string file = absolute(path);
  nlohmann::json request;
  request["file"] = file;
  request["args"] = args;
  const PackagePaths known = known_packages(file, packages);
  request["packages"] = known;
  nlohmann::json roots = nlohmann::json::array({fs::path(file).parent_path().string()});
  for (const std::string& f : folders) roots.push_back(absolute(f));
  for (const auto& [name, folder] : known) roots.push_back(absolute(folder));
  request["roots"] = roots;

  const char* script_env = std::getenv("CELLPLAN_XACRO_SCRIPT");
  const std::string script = script_env && *script_env ? script_env : CELLPLAN_XACRO_SCRIPT;
  const std::string install = "; scripts/setup.sh installs Node.js (Debian's nodejs, npm) and xacro-parser "
                              "(npm ci in scripts/xacro), or expand it where ROS is installed "
                              "(xacro FILE > robot.urdf) and name the .urdf";
  const std::string cache_dir = default_cache_dir();
  const std::string entry = cache_dir.empty() ? std::string() : cache_entry(cache_dir, request, script);
  if (!entry.empty()) {
    if (std::optional<ExpandedDescription> cached = cached_expansion(entry)) return *cached;
  }
  if (!fs::is_directory(fs::path(script).parent_path() / "node_modules" / "xacro-parser", ec)) {
    throw InputError(path, 0, "robot.urdf", "expanding xacro needs the npm package xacro-parser next to " + script + install);
  }
  const ProgramRun r = run_program({"node", script}, request.dump(), kXacroTimeout);
  if (r.status == 127 || r.status < 0) throw InputError(path, 0, "robot.urdf", "expanding xacro needs Node.js: cannot run node" + install);
  if (r.timed_out) {
    throw InputError(path, 0, "xacro", "the expansion did not finish in " + std::to_string(static_cast<int>(kXacroTimeout)) +
                                           " s (a macro that calls itself?)");
  }
  nlohmann::json answer;
  try {
    answer = nlohmann::json::parse(r.output);
  } catch (const nlohmann::json::exception&) {
    throw InputError(path, 0, "xacro", "the xacro expansion failed: " + excerpt(r.errors.empty() ? r.output : r.errors, 2000));
  }
  if (answer.contains("error")) {
    const nlohmann::json& e = answer["error"];
    throw InputError(e.value("file", file), e.value("line", 0), "xacro", e.value("message", std::string("expansion failed")));
  }
  ExpandedDescription out;
  out.text = answer.value("urdf", std::string());
  for (const auto& f : answer.value("files", nlohmann::json::array())) out.files.push_back(f.get<std::string>());
  if (!entry.empty() && !out.files.empty()) store_expansion(entry, out);
  return out;
}

RobotModel load_robot_description(const std::string& path, const XacroArgs& args, const PackagePaths& packages,
                                  const std::vector<std::string>& folders, std::vector<std::string>* files,
                                  const RobotDynamicsFile* dynamics) {
  if (!is_xacro(path)) {
    if (files) files->clear();
    if (!dynamics) return load_urdf(path, packages, folders);
    const std::string text = read_input_file(path, kMaxUrdfBytes, "URDF file");
    return parse_urdf(supplement_urdf(text, path, *dynamics), path, packages, folders);
  }
  const ExpandedDescription d = expand_xacro(path, args, packages, folders);
  if (files) *files = d.files;
  const std::string urdf = dynamics ? supplement_urdf(d.text, path, *dynamics) : d.text;
  try {
    return parse_urdf(urdf, path, packages, folders);
  } catch (const InputError& e) {
    throw InputError(e.file(), 0, e.field(),
                     e.message() + (e.line() > 0 ? " (line " + std::to_string(e.line()) + " of the URDF expanded from it;" : " (in the URDF expanded from it;") +
                         " `cellplan urdf` prints that URDF)");
  }
}

}  // namespace cellplan
