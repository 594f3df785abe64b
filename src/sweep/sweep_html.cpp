// sweep.html: the sweep at a glance, one offline file (inline SVG, no scripts): a heat
// map of the cycle time over the first two parameters with the non-deployable region
// marked, the Pareto front of cycle time against clearance, the fastest variants.
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "cellplan/json.h"
#include "cellplan/sweep.h"

namespace cellplan {
namespace {

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return "–";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << x;
  return s.str();
}

/// Viridis-like ramp: 0 (fast) dark blue → 1 (slow) yellow.
std::string ramp(double t) {
  static const double stops[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 4;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(stops[i][0] + f * (stops[i + 1][0] - stops[i][0])),
                static_cast<int>(stops[i][1] + f * (stops[i + 1][1] - stops[i][1])),
                static_cast<int>(stops[i][2] + f * (stops[i + 1][2] - stops[i][2])));
  return buf;
}

struct Axis {
  double lo, hi;
  double at(double x, double a, double b) const { return hi > lo ? a + (x - lo) / (hi - lo) * (b - a) : (a + b) / 2; }
};

std::string heat_map(const SweepSpec& spec, const std::vector<SweepRow>& rows, double t_lo, double t_hi) {
  constexpr double W = 560, H = 400, L = 70, B = 50, R = 20, T = 20;
  const bool two = spec.parameters.size() >= 2;
  const SweepParameter& px = spec.parameters[0];
  std::ostringstream s;
  s << "<svg width='" << W << "' height='" << H << "' viewBox='0 0 " << W << " " << H << "' role='img'>"
    << "<defs><pattern id='hatch' width='8' height='8' patternUnits='userSpaceOnUse' patternTransform='rotate(45)'>"
    << "<rect width='8' height='8' fill='#eee'/><line x1='0' y1='0' x2='0' y2='8' stroke='#c33' stroke-width='3'/></pattern></defs>";
  auto span = [&](std::size_t d) {
    double lo = spec.parameters[d].lo, hi = spec.parameters[d].hi;
    for (const SweepRow& r : rows) lo = std::min(lo, r.values[d]), hi = std::max(hi, r.values[d]);
    return Axis{lo, hi};
  };
  const Axis ax = span(0);
  const Axis ay = two ? span(1) : Axis{t_lo, t_hi};
  const double x0 = L, x1 = W - R, y0 = H - B, y1 = T;
  auto colour = [&](double t) { return ramp(t_hi > t_lo ? (t - t_lo) / (t_hi - t_lo) : 0.0); };
  if (spec.sampling == SweepSampling::kGrid && two) {
    // One cell per (x, y) of the grid: the best deployable cycle time over the other
    // parameters, hatched when no variant there is deployable.
    std::vector<double> xs = px.values, ys = spec.parameters[1].values;
    std::sort(xs.begin(), xs.end());
    xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
    std::sort(ys.begin(), ys.end());
    ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
    std::map<std::pair<double, double>, double> best;
    for (const SweepRow& r : rows) {
      double& b = best.try_emplace({r.values[0], r.values[1]}, NAN).first->second;
      if (r.deployable && std::isfinite(r.cycle_time) && !(b <= r.cycle_time)) b = r.cycle_time;
    }
    const double cw = (x1 - x0) / static_cast<double>(xs.size()), ch = (y0 - y1) / static_cast<double>(ys.size());
    for (std::size_t i = 0; i < xs.size(); ++i) {
      for (std::size_t k = 0; k < ys.size(); ++k) {
        const double t = best.count({xs[i], ys[k]}) ? best[{xs[i], ys[k]}] : NAN;
        s << "<rect x='" << x0 + i * cw << "' y='" << y0 - (k + 1) * ch << "' width='" << cw << "' height='" << ch << "' fill='"
          << (std::isfinite(t) ? colour(t) : "url(#hatch)") << "' stroke='#fff'><title>" << escape(px.name) << " = "
          << format_number(xs[i]) << ", " << escape(spec.parameters[1].name) << " = " << format_number(ys[k]) << ": "
          << (std::isfinite(t) ? fixed(t, 3) + " s" : std::string("not deployable")) << "</title></rect>";
        if (xs.size() * ys.size() <= 400) {
          s << "<text x='" << x0 + (i + 0.5) * cw << "' y='" << y0 - (k + 0.5) * ch + 4 << "' font-size='11' text-anchor='middle' fill='"
            << (std::isfinite(t) ? "#fff" : "#900") << "'>" << (std::isfinite(t) ? fixed(t, 2) : std::string("×")) << "</text>";
        }
      }
    }
    for (std::size_t i = 0; i < xs.size(); ++i) {
      s << "<text x='" << x0 + (i + 0.5) * cw << "' y='" << y0 + 16 << "' font-size='11' text-anchor='middle'>" << format_number(xs[i]) << "</text>";
    }
    for (std::size_t k = 0; k < ys.size(); ++k) {
      s << "<text x='" << x0 - 6 << "' y='" << y0 - (k + 0.5) * ch + 4 << "' font-size='11' text-anchor='end'>" << format_number(ys[k]) << "</text>";
    }
  } else {
    // Samples (or one parameter): a point per variant; a cross where not deployable.
    s << "<rect x='" << x0 << "' y='" << y1 << "' width='" << x1 - x0 << "' height='" << y0 - y1 << "' fill='#fafafa' stroke='#ccc'/>";
    for (const SweepRow& r : rows) {
      const double yv = two ? r.values[1] : r.cycle_time;
      const double x = ax.at(r.values[0], x0 + 8, x1 - 8);
      const double y = std::isfinite(yv) ? ay.at(yv, y0 - 8, y1 + 8) : y0 - 8;
      if (r.deployable && std::isfinite(r.cycle_time)) {
        s << "<circle cx='" << x << "' cy='" << y << "' r='6' fill='" << colour(r.cycle_time) << "'><title>variant " << r.variant << ": "
          << fixed(r.cycle_time, 3) << " s</title></circle>";
      } else {
        s << "<path d='M" << x - 5 << "," << y - 5 << "l10,10m0,-10l-10,10' stroke='#c33' stroke-width='2.5'><title>variant " << r.variant
          << ": not deployable: " << escape(r.reason) << "</title></path>";
      }
    }
    for (int k = 0; k <= 4; ++k) {
      const double vx = ax.lo + (ax.hi - ax.lo) * k / 4, vy = ay.lo + (ay.hi - ay.lo) * k / 4;
      s << "<text x='" << ax.at(vx, x0 + 8, x1 - 8) << "' y='" << y0 + 16 << "' font-size='11' text-anchor='middle'>" << fixed(vx, 3) << "</text>";
      s << "<text x='" << x0 - 6 << "' y='" << ay.at(vy, y0 - 8, y1 + 8) + 4 << "' font-size='11' text-anchor='end'>" << fixed(vy, 3) << "</text>";
    }
  }
  s << "<text x='" << (x0 + x1) / 2 << "' y='" << H - 12 << "' font-size='13' text-anchor='middle'>" << escape(px.name) << "</text>"
    << "<text transform='translate(16," << (y0 + y1) / 2 << ") rotate(-90)' font-size='13' text-anchor='middle'>"
    << (two ? escape(spec.parameters[1].name) : std::string("cycle time (s)")) << "</text></svg>";
  return s.str();
}

std::string pareto_plot(const std::vector<SweepRow>& rows, const std::vector<std::size_t>& front) {
  constexpr double W = 560, H = 360, L = 70, B = 50, R = 20, T = 20;
  std::ostringstream s;
  s << "<svg width='" << W << "' height='" << H << "' viewBox='0 0 " << W << " " << H << "' role='img'>";
  double c_lo = INFINITY, c_hi = -INFINITY, t_lo = INFINITY, t_hi = -INFINITY;
  for (const SweepRow& r : rows) {
    if (!r.deployable || !std::isfinite(r.min_clearance) || !std::isfinite(r.cycle_time)) continue;
    c_lo = std::min(c_lo, r.min_clearance * 1e3), c_hi = std::max(c_hi, r.min_clearance * 1e3);
    t_lo = std::min(t_lo, r.cycle_time), t_hi = std::max(t_hi, r.cycle_time);
  }
  if (!std::isfinite(c_lo)) return "<p>No deployable variant with a checked clearance.</p>";
  const Axis ac{c_lo, c_hi}, at{t_lo, t_hi};
  const double x0 = L, x1 = W - R, y0 = H - B, y1 = T;
  s << "<rect x='" << x0 << "' y='" << y1 << "' width='" << x1 - x0 << "' height='" << y0 - y1 << "' fill='#fafafa' stroke='#ccc'/>";
  for (const SweepRow& r : rows) {
    if (!r.deployable || !std::isfinite(r.min_clearance) || !std::isfinite(r.cycle_time)) continue;
    s << "<circle cx='" << ac.at(r.min_clearance * 1e3, x0 + 8, x1 - 8) << "' cy='" << at.at(r.cycle_time, y0 - 8, y1 + 8)
      << "' r='4' fill='#999'><title>variant " << r.variant << "</title></circle>";
  }
  s << "<polyline fill='none' stroke='#c33' stroke-width='2' points='";
  for (std::size_t i : front) s << ac.at(rows[i].min_clearance * 1e3, x0 + 8, x1 - 8) << "," << at.at(rows[i].cycle_time, y0 - 8, y1 + 8) << " ";
  s << "'/>";
  for (std::size_t i : front) {
    s << "<circle cx='" << ac.at(rows[i].min_clearance * 1e3, x0 + 8, x1 - 8) << "' cy='" << at.at(rows[i].cycle_time, y0 - 8, y1 + 8)
      << "' r='6' fill='#c33'><title>variant " << rows[i].variant << ": " << fixed(rows[i].cycle_time, 3) << " s, "
      << fixed(rows[i].min_clearance * 1e3, 1) << " mm</title></circle>";
  }
  for (int k = 0; k <= 4; ++k) {
    const double vx = c_lo + (c_hi - c_lo) * k / 4, vy = t_lo + (t_hi - t_lo) * k / 4;
    s << "<text x='" << ac.at(vx, x0 + 8, x1 - 8) << "' y='" << y0 + 16 << "' font-size='11' text-anchor='middle'>" << fixed(vx, 1) << "</text>";
    s << "<text x='" << x0 - 6 << "' y='" << at.at(vy, y0 - 8, y1 + 8) + 4 << "' font-size='11' text-anchor='end'>" << fixed(vy, 3) << "</text>";
  }
  s << "<text x='" << (x0 + x1) / 2 << "' y='" << H - 12 << "' font-size='13' text-anchor='middle'>minimum clearance (mm)</text>"
    << "<text transform='translate(16," << (y0 + y1) / 2 << ") rotate(-90)' font-size='13' text-anchor='middle'>cycle time (s)</text></svg>";
  return s.str();
}

}  // namespace

std::string sweep_html(const SweepSpec& spec, const std::vector<SweepRow>& rows, const std::string& report_link) {
  double t_lo = INFINITY, t_hi = -INFINITY;
  std::size_t deployable = 0;
  for (const SweepRow& r : rows) {
    if (!r.deployable || !std::isfinite(r.cycle_time)) continue;
    ++deployable;
    t_lo = std::min(t_lo, r.cycle_time), t_hi = std::max(t_hi, r.cycle_time);
  }
  const std::optional<std::size_t> best = best_row(rows);
  const std::vector<std::size_t> front = pareto_front(rows);
  std::ostringstream h;
  h << "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>cellplan sweep: " << escape(spec.file) << "</title>"
    << "<style>body{font:14px system-ui,sans-serif;margin:24px;max-width:1200px}table{border-collapse:collapse}"
    << "td,th{padding:3px 8px;border-bottom:1px solid #ddd;text-align:right}th{background:#f3f3f3}"
    << ".l{text-align:left}.no{color:#a00}.fig{display:inline-block;vertical-align:top;margin-right:24px}</style></head><body>"
    << "<h1>Layout sweep</h1><p>Sweep <code>" << escape(spec.file) << "</code> over the cell <code>" << escape(spec.cell_file)
    << "</code>: " << rows.size() << " variants (" << (spec.sampling == SweepSampling::kGrid ? "grid" : spec.sampling == SweepSampling::kSobol ? "Sobol" : "Latin hypercube")
    << "), " << deployable << " deployable.</p>";
  if (best) {
    const SweepRow& b = rows[*best];
    h << "<p><b>Fastest deployable layout</b>: variant " << b.variant << ", cycle time " << fixed(b.cycle_time, 4)
      << " s, minimum clearance " << fixed(b.min_clearance * 1e3, 1) << " mm (" << escape(b.clearance_between)
      << "; the cell keeps " << fixed(b.required_clearance * 1e3, 1) << " mm from objects) (";
    for (std::size_t d = 0; d < spec.parameters.size(); ++d) h << (d ? ", " : "") << escape(spec.parameters[d].name) << " = " << format_number(b.values[d]);
    h << "); cell file <a href='best.yaml'>best.yaml</a>";
    if (!report_link.empty()) h << ", <a href='" << escape(report_link) << "'>its full report</a>";
    h << ".</p>";
  } else {
    h << "<p class='no'><b>No variant is deployable.</b> The reasons are in the table below and in results.csv.</p>";
  }
  h << "<div class='fig'><h2>Cycle time</h2>" << heat_map(spec, rows, t_lo, t_hi)
    << "<p>Colour: cycle time from " << fixed(t_lo, 3) << " s (dark) to " << fixed(t_hi, 3)
    << " s (yellow); red hatching or crosses: not deployable.</p></div>";
  h << "<div class='fig'><h2>Cycle time against clearance</h2>" << pareto_plot(rows, front)
    << "<p>Red: the Pareto front (" << front.size() << " variants) — no other deployable variant is both faster and further from every obstacle.</p></div>";
  std::vector<std::size_t> order(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const bool da = rows[a].deployable && std::isfinite(rows[a].cycle_time), db = rows[b].deployable && std::isfinite(rows[b].cycle_time);
    if (da != db) return da;
    return da && rows[a].cycle_time < rows[b].cycle_time;
  });
  constexpr std::size_t kShown = 50;
  h << "<h2>Variants" << (rows.size() > kShown ? " (the first " + std::to_string(kShown) + "; all in results.csv)" : std::string()) << "</h2><table><tr><th>variant</th>";
  for (const SweepParameter& p : spec.parameters) h << "<th>" << escape(p.name) << "</th>";
  h << "<th>deployable</th><th>cycle time (s)</th><th>clearance (mm)</th><th class='l'>closest</th><th>torque ratio</th>"
    << "<th>joint margin</th><th class='l'>reason</th></tr>";
  for (std::size_t k = 0; k < std::min(kShown, order.size()); ++k) {
    const SweepRow& r = rows[order[k]];
    h << "<tr><td>" << r.variant << "</td>";
    for (double v : r.values) h << "<td>" << format_number(v) << "</td>";
    h << "<td" << (r.deployable ? ">yes" : " class='no'>no") << "</td><td>" << fixed(r.cycle_time, 4) << "</td><td>"
      << fixed(r.min_clearance * 1e3, 1) << "</td><td class='l'>" << escape(r.clearance_between) << "</td><td>" << fixed(r.peak_torque_ratio, 3)
      << "</td><td>" << fixed(r.joint_margin, 3) << "</td><td class='l'>" << escape(r.reason) << "</td></tr>";
  }
  h << "</table></body></html>\n";
  return h.str();
}

}  // namespace cellplan
