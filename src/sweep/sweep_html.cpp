// sweep.html: the sweep's data for the page (src/report/sweep.html and sweep.js, web code
// embedded at build time), written inline so that the page is one offline file.
#include <string>

#include "cellplan/json.h"
#include "cellplan/sweep.h"

namespace cellplan {
namespace detail {
extern const char* const kSweepHtml;  // src/report/sweep.html, embedded at build time
}  // namespace detail

namespace {

/// The unit of a parameter's values, from what its first path sets: a scale factor is
/// "×"; positions and lengths are in m, angles in rad.
std::string parameter_unit(const SweepParameter& p) {
  if (p.mode == SweepMode::kScale) return "×";
  if (p.paths.empty()) return "";
  std::string last = p.paths.front();
  if (const auto dot = last.rfind('.'); dot != std::string::npos) last = last.substr(dot + 1);
  if (const auto bracket = last.find('['); bracket != std::string::npos) last = last.substr(0, bracket);
  if (last == "rpy" || last == "theta" || last == "chi") return "rad";
  if (last == "xyz" || last == "x" || last == "y" || last == "z" || last == "r" || last == "zeta") return "m";
  return "";
}

const char* sampling_name(SweepSampling s) {
  return s == SweepSampling::kGrid ? "grid" : s == SweepSampling::kSobol ? "sobol" : "lhs";
}

}  // namespace

Json sweep_page_data(const SweepSpec& spec, const std::vector<SweepRow>& rows, const std::string& report_link) {
  Json j = Json::object();
  j["file"] = spec.file;
  j["cell_file"] = spec.cell_file;
  j["sampling"] = sampling_name(spec.sampling);
  Json params = Json::array();
  for (const SweepParameter& p : spec.parameters) {
    Json o = Json::object();
    o["name"] = p.name;
    o["unit"] = parameter_unit(p);
    o["grid_values"] = Json(p.values);
    o["lo"] = p.lo;
    o["hi"] = p.hi;
    params.push_back(o);
  }
  j["parameters"] = params;
  Json rs = Json::array();
  for (const SweepRow& r : rows) {
    Json o = row_to_json(spec, r);
    o.erase("plan_ms");  // a view of the results: the same page for the same sweep
    rs.push_back(o);
  }
  j["rows"] = rs;
  const std::optional<std::size_t> best = best_row(rows);
  j["best"] = best ? Json(*best) : Json();
  j["front"] = Json(pareto_front(rows));
  j["report_link"] = report_link;
  return j;
}

std::string sweep_html(const SweepSpec& spec, const std::vector<SweepRow>& rows, const std::string& report_link) {
  std::string data = dump_json(sweep_page_data(spec, rows, report_link), 0);
  // Inside <script>: no "</" may close it early (a cell name could hold "</script>").
  for (std::size_t at = data.find("</"); at != std::string::npos; at = data.find("</", at + 3)) data.replace(at, 2, "<\\/");
  std::string page = detail::kSweepHtml;
  const std::string slot = "/*CELLPLAN_SWEEP_DATA*/null";
  page.replace(page.find(slot), slot.size(), data);
  return page;
}

}  // namespace cellplan
