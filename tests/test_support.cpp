#include "test_support.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <set>
#include <stdexcept>

#include <sys/wait.h>
#include <unistd.h>

#include "cellplan/cell_loader.h"

#include <gtest/gtest.h>

namespace cellplan::testing {

std::string source_path(const std::string& relative) {
  return std::string(CELLPLAN_SOURCE_DIR) + "/" + relative;
}

std::string paper_path(const std::string& file) { return std::string(CELLPLAN_PAPER_DIR) + "/" + file; }

std::string paper_cell_text() {
  std::string t = read_file(source_path("cells/paper_pick_place.yaml"));
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto pos = t.find(from);
    if (pos == std::string::npos) throw std::runtime_error("no '" + from + "'");
    t.replace(pos, from.size(), to);
  };
  replace("urdf: robots/paper_arm.urdf", "urdf: " + source_path("cells/robots/paper_arm.urdf"));
  replace("mesh: ../meshes/tray.stl", "mesh: " + source_path("meshes/tray.stl"));
  replace("mesh: ../meshes/obstacle.stl", "mesh: " + source_path("meshes/obstacle.stl"));
  return t;
}

const Cell& paper_cell() {
  static const Cell cell = load_cell(source_path("cells/paper_pick_place.yaml"));
  return cell;
}

std::vector<Eigen::Vector4d> paper_arm_closed_form(double r, double zeta, double theta,
                                                   double chi) {
  const double two_pi = 2 * M_PI;
  // Wrist P from the tip Q: the hand points along (sin chi, -cos chi) in (e_r, e_3).
  const double rp = r - kL4 * std::sin(chi);
  const double zp = zeta + kL4 * std::cos(chi);
  // Planar 2R from the shoulder: P = L2 (cos q2, sin q2) + L3 (cos psi, sin psi) with
  // psi = q2 + q3 - pi, so q3 - pi is the relative elbow angle.
  const double x = rp, y = zp - kL1;
  const double c = (x * x + y * y - kL2 * kL2 - kL3 * kL3) / (2 * kL2 * kL3);
  std::vector<Eigen::Vector4d> out;
  if (std::abs(c) > 1) return out;
  const double e = std::acos(std::clamp(c, -1.0, 1.0));
  for (double rel : {e, -e}) {
    double q2 = std::atan2(y, x) - std::atan2(kL3 * std::sin(rel), kL2 + kL3 * std::cos(rel));
    double q3 = M_PI + rel;
    q2 -= two_pi * std::floor((q2 + M_PI) / two_pi);  // (-pi, pi]
    if (q2 < -M_PI / 2 || q2 > M_PI / 2) continue;
    double q4 = 1.5 * M_PI + chi - q2 - q3;
    q4 -= two_pi * std::floor((q4 + M_PI / 2) / two_pi);  // [-pi/2, 3pi/2)
    double q1 = theta - two_pi * std::floor(theta / two_pi);  // [0, 2pi)
    out.emplace_back(q1, q2, q3, q4);
    if (q1 == 0.0) out.emplace_back(two_pi, q2, q3, q4);
    if (rel == 0.0) break;  // the two branches coincide
  }
  return out;
}

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  throw std::runtime_error("no column " + name);
}

namespace {
std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) {
      out.push_back(cur);
      cur.clear();
    } else cur += c;
  }
  out.push_back(cur);
  return out;
}
}  // namespace

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  CsvTable t;
  std::string line;
  std::getline(in, line);
  auto chomp = [](std::string& l) {
    if (!l.empty() && l.back() == '\r') l.pop_back();  // the paper's tables have CRLF ends
  };
  chomp(line);
  t.header = split_csv_line(line);
  while (std::getline(in, line)) {
    chomp(line);
    if (!line.empty()) t.rows.push_back(split_csv_line(line));
  }
  return t;
}

namespace {
// A SAX pass that keeps the keys of every open object: a key seen twice is an error
// nlohmann's DOM parser would hide (the last one wins).
struct DuplicateKeyCheck : nlohmann::json_sax<Json> {
  std::vector<std::set<std::string>> open;
  std::string duplicate, error;
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { open.emplace_back(); return true; }
  bool key(string_t& k) override {
    if (!open.back().insert(k).second && duplicate.empty()) duplicate = k;
    return true;
  }
  bool end_object() override { open.pop_back(); return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    error = e.what();
    return false;
  }
};
}  // namespace

Json parse_json(const std::string& text, const std::string& what) {
  DuplicateKeyCheck check;
  Json::sax_parse(text, &check);
  if (!check.error.empty()) {
    ADD_FAILURE() << what << ": not JSON: " << check.error;
    return Json();
  }
  if (!check.duplicate.empty()) {
    ADD_FAILURE() << what << ": key \"" << check.duplicate << "\" twice in one object";
    return Json();
  }
  return Json::parse(text);
}

Json read_json(const std::string& path) {
  std::string text = read_file(path);
  const std::string prefix = "window.CELLPLAN_REPORT = ";
  if (text.compare(0, prefix.size(), prefix) == 0) {
    text = text.substr(prefix.size());
    while (!text.empty() && (text.back() == '\n' || text.back() == ';')) text.pop_back();
  }
  return parse_json(text, path);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int run_command(const std::string& command, std::string* output) {
  const std::string full = command + " 2>&1";
  FILE* pipe = ::popen(full.c_str(), "r");
  if (!pipe) throw std::runtime_error("popen failed");
  std::array<char, 4096> buf{};
  std::string out;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string meshes_from_temp_dir() {
  // Temporary folders are /tmp/cellplan_test_*: two levels below the root.
  return "../.." + source_path("meshes/");
}

std::string chromium(const std::string& dir, const std::string& args) {
  return "chromium --headless --no-sandbox --disable-gpu --use-angle=swiftshader --enable-unsafe-swiftshader "
         "--disable-background-networking --disable-component-update --disable-sync --no-first-run "
         "--disable-quic --user-data-dir=" + dir + "/chromium-profile --virtual-time-budget=8000 " + args;
}

Json page_selftest(const std::string& page) {
  const std::string dir = std::filesystem::path(page).parent_path().string();
  std::string dom;
  run_command(chromium(dir, "--dump-dom 'file://" + page + "#selftest'") + " 2>/dev/null", &dom);
  const auto at = dom.find("SELFTEST {");
  if (at == std::string::npos) return Json();
  return parse_json(dom.substr(at + 9, dom.find('<', at) - at - 9), "the self-test's result");
}

std::string make_temp_dir() {
  char tmpl[] = "/tmp/cellplan_test_XXXXXX";
  const char* d = ::mkdtemp(tmpl);
  if (!d) throw std::runtime_error("mkdtemp failed");
  return d;
}

}  // namespace cellplan::testing
