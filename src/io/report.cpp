#include "cellplan/report.h"

#include <algorithm>
#include <optional>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cellplan/output_folder.h"
#include "cellplan/output_records.h"
#include "cellplan/plan_output.h"
#include "cellplan/check_report.h"
#include "cellplan/curve_deviation.h"
#include "cellplan/forward_kinematics.h"
#include "cellplan/json.h"
#include "cellplan/triangle_mesh.h"
#include "cellplan/workspace.h"

namespace cellplan {
namespace detail {
extern const char* const kReportHtml;  // src/report/report.html, embedded at build time
}  // namespace detail
namespace {

namespace fs = std::filesystem;

Json matrix_json(const Pose& X) {  // column-major, as THREE.Matrix4.fromArray reads it
  Json a = Json::array();
  const Eigen::Matrix4d M = X.matrix();
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) a.push_back(M(r, c));
  }
  return a;
}

/// The bounding box of a mesh as a mesh (12 triangles).
TriangleMesh box_of(const TriangleMesh& m) {
  Eigen::Vector3d lo = m.vertices.front(), hi = lo;
  for (const Eigen::Vector3d& p : m.vertices) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  TriangleMesh b;
  for (int i = 0; i < 8; ++i) b.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) b.triangles.emplace_back(t[0], t[1], t[2]);
  return b;
}

/// A mesh for the 3-D view. Bounded: a mesh above 20 000 triangles is drawn as its
/// bounding box (the report's size must not follow the meshes' detail).
Json mesh_json(const TriangleMesh& full, const Pose& X) {
  constexpr std::size_t kViewTriangles = 20000;
  const TriangleMesh boxed = full.triangles.size() > kViewTriangles ? box_of(full) : TriangleMesh{};
  const TriangleMesh& m = full.triangles.size() > kViewTriangles ? boxed : full;
  Json v = Json::array(), t = Json::array();
  for (const Eigen::Vector3d& p : m.vertices) {
    const Eigen::Vector3d q = X * p;
    v.push_back(q.x());
    v.push_back(q.y());
    v.push_back(q.z());
  }
  for (const Eigen::Vector3i& f : m.triangles) {
    t.push_back(f[0]);
    t.push_back(f[1]);
    t.push_back(f[2]);
  }
  Json o = Json::object();
  o["vertices"] = v;
  o["triangles"] = t;
  if (&m == &boxed) o["simplified"] = true;
  return o;
}

Json series(const std::vector<Eigen::VectorXd>& v, int a, const std::vector<std::size_t>& at) {
  Json s = Json::array();
  for (std::size_t i : at) s.push_back(v[i][a]);
  return s;
}

Json series(const std::vector<double>& v, const std::vector<std::size_t>& at) {
  Json s = Json::array();
  for (std::size_t i : at) s.push_back(v[i]);
  return s;
}

/// The samples the report draws, bounded: all up to 3000, beyond that every k-th and each
/// joint's extremes of q̇, q̈ and τ (the plots keep their peaks; a 900-point seam has
/// 18 000 samples, which trajectory.csv keeps in full).
std::vector<std::size_t> report_samples(const TrajectorySamples& s) {
  constexpr std::size_t kMax = 3000;
  const std::size_t m = s.t.size();
  std::vector<std::size_t> at;
  if (m <= kMax) {
    for (std::size_t i = 0; i < m; ++i) at.push_back(i);
    return at;
  }
  const std::size_t stride = (m + kMax - 1) / kMax;
  for (std::size_t i = 0; i < m; i += stride) at.push_back(i);
  at.push_back(m - 1);
  for (const std::vector<Eigen::VectorXd>* v : {&s.qd, &s.qdd, &s.torque}) {
    if (v->empty()) continue;
    for (Eigen::Index a = 0; a < (*v)[0].size(); ++a) {
      std::size_t lo = 0, hi = 0;
      for (std::size_t i = 1; i < v->size(); ++i) {
        if ((*v)[i][a] < (*v)[lo][a]) lo = i;
        if ((*v)[i][a] > (*v)[hi][a]) hi = i;
      }
      at.push_back(lo);
      at.push_back(hi);
    }
  }
  std::sort(at.begin(), at.end());
  at.erase(std::unique(at.begin(), at.end()), at.end());
  return at;
}

/// The support points, their kinds and how many configurations are collision-free.
Json report_points(const Plan& plan) {
  Json pts = Json::array();
  for (const SupportPointResult& p : plan.points) {
    Json o = support_point_summary(p, plan.collision.checked);
    Json feasible = Json::array();
    for (std::size_t k = 0; k < p.ik.configurations.size(); ++k) feasible.push_back(collision_free(p, k));
    o["feasible"] = feasible;
    pts.push_back(o);
  }
  return pts;
}

/// The key figures: cycle time, gains over the alternatives, peak torque, clearance.
Json report_figures(const Cell& cell, const Plan& plan) {
  Json fig = Json::object();
  fig["cycle_time"] = plan.timing ? Json(plan.timing->trajectory.duration()) : Json();
  // The headline gain is over the best alternative timed (the fastest other sequence):
  // what the planned choice is worth. The gain over the slowest says little (a k-best
  // tail can be arbitrarily slow) and is shown second.
  std::optional<double> best_alternative, slowest_alternative;
  for (std::size_t i = 0; i < plan.candidates.size(); ++i) {
    if (static_cast<int>(i) == plan.chosen_candidate) continue;  // the planned one
    const CandidateTiming& c = plan.candidates[i];
    best_alternative = best_alternative ? std::min(*best_alternative, c.gain) : c.gain;
    slowest_alternative = slowest_alternative ? std::max(*slowest_alternative, c.gain) : c.gain;
  }
  fig["gain_over_best_alternative"] = best_alternative ? Json(*best_alternative) : Json();
  fig["gain_over_slowest_alternative"] = slowest_alternative ? Json(*slowest_alternative) : Json();
  fig["peak_torque"] = plan.timing && cell.robot.dynamics_known ? Json(plan.dynamics.peak_torque) : Json();
  fig["effort_limits"] = Json(cell.group.limits.effort());
  fig["events"] = plan.timing ? events_to_json(*plan.timing) : Json::array();
  fig["min_clearance"] = std::isfinite(plan.collision.min_clearance.distance) ? Json(plan.collision.min_clearance.distance) : Json();
  fig["min_clearance_bodies"] = plan.collision.min_clearance.body_a.empty() ? Json()
                                                                           : Json(plan.collision.min_clearance.body_a + " / " + plan.collision.min_clearance.body_b);
  Json timings = Json::object();
  for (const StageTiming& t : plan.timings) timings[t.stage] = t.ms;
  fig["timings_ms"] = timings;
  fig["insertions"] = plan.insertions;
  return fig;
}

Json report_candidates(const Plan& plan) {
  Json cands = Json::array();
  for (std::size_t i = 0; i < plan.candidates.size(); ++i) {
    Json o = Json::object();
    o["kind"] = describe(plan.candidates[i], plan.collision.checked);
    o["duration"] = plan.candidates[i].duration;
    o["gain"] = plan.candidates[i].gain;
    o["chosen"] = static_cast<int>(i) == plan.chosen_candidate;
    cands.push_back(o);
  }
  return cands;
}

/// Time series and limits, and (topp) the phase plane.
void add_report_series(Json& j, const Cell& cell, const Plan& plan) {
  const int n = cell.group.dof();
  if (plan.timing) {
    Json ts = Json::object();
    const std::vector<std::size_t> at = report_samples(plan.samples);
    ts["t"] = series(plan.samples.t, at);
    Json q = Json::array(), qd = Json::array(), qdd = Json::array(), tau = Json::array();
    for (int a = 0; a < n; ++a) {
      q.push_back(series(plan.samples.q, a, at));
      qd.push_back(series(plan.samples.qd, a, at));
      qdd.push_back(series(plan.samples.qdd, a, at));
      tau.push_back(series(plan.samples.torque, a, at));
    }
    ts["samples_total"] = static_cast<long long>(plan.samples.t.size());
    ts["q"] = q;
    ts["qd"] = qd;
    ts["qdd"] = qdd;
    ts["tau"] = cell.robot.dynamics_known ? tau : Json();  // unknown masses: no torque plot
    ts["knots"] = Json(plan.timing->knot_of_support_point);
    ts["lower"] = Json(cell.group.limits.lower());
    ts["upper"] = Json(cell.group.limits.upper());
    ts["v_max"] = Json(cell.planner.velocity_limits);
    ts["a_max"] = cell.planner.timing.acceleration_limits ? Json(*cell.planner.timing.acceleration_limits) : Json();
    ts["effort"] = Json(cell.group.limits.effort());
    j["trajectory"] = ts;
    // The time-optimal timing's phase plane: ṡ(s) against the maximum velocity curve,
    // with the support points' path parameters.
    const TimingResult& tm = *plan.timing;
    if (tm.method == TimingMethod::kTopp && tm.path && !tm.topp.phase.s.empty()) {
      Json ph = Json::object();
      ph["s"] = Json(tm.topp.phase.s);
      ph["sd"] = Json(tm.topp.phase.sd);
      ph["sd_max"] = Json(tm.topp.phase.sd_max);
      if (!tm.topp.phase.smoothed_s.empty()) {
        ph["smoothed_s"] = Json(tm.topp.phase.smoothed_s);
        ph["smoothed_sd"] = Json(tm.topp.phase.smoothed_sd);
      }
      std::vector<double> knots;
      for (int k : tm.path_knot_of_support_point) knots.push_back(tm.path->s[static_cast<std::size_t>(k)]);
      ph["knots"] = Json(knots);
      j["phase"] = ph;
    }
  }
}

/// Γ_L: layers, node feasibility, edge states, MINPATH and the planned sequence.
Json report_graph(const Plan& plan) {
  Json g = Json::object();
  Json sizes = Json::array();
  for (int k = 0; k < plan.graph.num_layers(); ++k) sizes.push_back(plan.graph.layer_size(k));
  g["layer_sizes"] = sizes;
  // Bounded: every edge while Γ_L is small; beyond that the checked ones (blocked
  // first) up to a cap, and per stretch the counts — the report's size must not grow
  // with the number of edges (a 50-point free-axis job has millions).
  constexpr std::size_t kAllEdges = 4000, kListedEdges = 4000;
  const std::size_t total = plan.edge_state.size();
  Json edges = Json::array(), summary = Json::array();
  std::size_t listed = 0;
  auto each_edge = [&](auto&& f) {
    std::size_t e = 0;
    for (int k = 0; k + 1 < plan.graph.num_layers(); ++k) {
      for (int a = 0; a < plan.graph.layer_size(k); ++a) {
        for (int b = 0; b < plan.graph.layer_size(k + 1); ++b, ++e) f(k, a, b, e < total ? static_cast<int>(plan.edge_state[e]) : 0);
      }
    }
  };
  if (total <= kAllEdges) {
    each_edge([&](int k, int a, int b, int st) { edges.push_back(Json(std::vector<int>{k, a, b, st})); });
    listed = total;
  } else {
    for (int wanted : {static_cast<int>(EdgeState::kBlocked), static_cast<int>(EdgeState::kFree)}) {
      each_edge([&](int k, int a, int b, int st) {
        if (st == wanted && listed < kListedEdges) {
          edges.push_back(Json(std::vector<int>{k, a, b, st}));
          ++listed;
        }
      });
    }
  }
  std::vector<std::array<long long, 3>> per(static_cast<std::size_t>(std::max(0, plan.graph.num_layers() - 1)), {0, 0, 0});
  each_edge([&](int k, int, int, int st) {
    auto& c = per[static_cast<std::size_t>(k)];
    ++c[0];
    if (st == static_cast<int>(EdgeState::kFree)) ++c[1];
    if (st == static_cast<int>(EdgeState::kBlocked)) ++c[2];
  });
  for (const auto& c : per) summary.push_back(Json(std::vector<long long>{c[0], c[1], c[2]}));
  g["edges"] = edges;
  g["edges_total"] = static_cast<long long>(total);
  g["edges_listed"] = static_cast<long long>(listed);
  g["edge_summary"] = summary;  // per stretch: [edges, checked free, blocked]
  g["minpath"] = plan.minpath.found ? Json(plan.minpath.sequence) : Json();
  g["planned"] = plan.path.found ? Json(plan.path.sequence) : Json();
  return g;
}

/// The configurations in the r–ζ plane (Bild 10): link origins of the chain.
Json report_arm_sections(const Cell& cell, const Plan& plan) {
  KinematicsData kin(cell.robot);
  std::vector<int> chain_links{cell.robot.root_link};
  for (int jt : cell.group.chain_joints) chain_links.push_back(cell.robot.joints[static_cast<std::size_t>(jt)].child_link);
  Json arms = Json::array();
  // Bounded: the planned configuration and the first others, 16 per layer and ~4000 in all.
  const int kSectionsPerLayer = std::clamp(4000 / std::max(1, plan.graph.num_layers()), 1, 16);
  for (int k = 0; k < plan.graph.num_layers(); ++k) {
    Json layer = Json::array();
    for (int c = 0; c < plan.graph.layer_size(k); ++c) {
      const bool planned = plan.path.found && plan.path.sequence[static_cast<std::size_t>(k)] == c;
      if (c >= kSectionsPerLayer && !planned) {
        layer.push_back(Json());  // keeps the index of configuration c
        continue;
      }
      forward_kinematics(cell.robot, cell.group.to_full(Eigen::Map<const Eigen::VectorXd>(plan.graph.config(k, c), plan.graph.dof)), kin);
      Json poly = Json::array();
      for (int l : chain_links) {
        const Eigen::Vector3d p = kin.X_WL[static_cast<std::size_t>(l)].translation();
        poly.push_back(Json(std::vector<double>{std::hypot(p.x(), p.y()), p.z()}));
      }
      layer.push_back(poly);
    }
    arms.push_back(layer);
  }
  return arms;
}

/// The curve C (given, inserted and proposed points, and its stretches).
Json report_curve(const Cell& cell, const Plan& plan) {
  Json curve = Json::array();
  for (std::size_t k = 0; k + 1 < plan.points.size(); ++k) {
    for (int i = 0; i < 8; ++i) {
      const PoseTarget t = curve_target(cell, plan.points[k].point, plan.points[k + 1].point, i / 8.0);
      curve.push_back(Json(Eigen::VectorXd(t.p_WT)));
    }
  }
  if (!plan.points.empty()) curve.push_back(Json(Eigen::VectorXd(plan.points.back().point.target.p_WT)));
  return curve;
}

/// The workspace section of the guided point.
Json report_workspace(const Cell& cell) {
  WorkspaceOptions wo;
  wo.samples = 20000;
  wo.resolution = 0.01;
  wo.seed = cell.planner.seed;
  const Workspace w = sample_workspace(cell.robot, cell.group, wo);
  Json ws = Json::object();
  ws["r_min"] = w.r_min;
  ws["zeta_min"] = w.zeta_min;
  ws["resolution"] = w.resolution;
  Json cells = Json::array();
  for (const auto& col : w.occupied) cells.push_back(Json(std::vector<int>(col.begin(), col.end())));
  ws["cells"] = cells;
  return ws;
}

/// 3-D: meshes of the links (in their link frames) and objects (in the world), and the
/// link poses along the motion (or at a first configuration when not planned).
void add_report_scene(Json& j, const Cell& cell, const Plan& plan) {
  const int n = cell.group.dof();
  KinematicsData kin(cell.robot);
  Json links = Json::array();
  std::vector<int> shown;
  for (std::size_t l = 0; l < cell.robot.links.size(); ++l) {
    const Link& link = cell.robot.links[l];
    if (link.collision.empty()) continue;
    Json o = Json::object();
    o["name"] = link.name;
    Json meshes = Json::array();
    for (const Geometry& g : link.collision) meshes.push_back(mesh_json(geometry_mesh(g), g.X_LG));
    o["meshes"] = meshes;
    links.push_back(o);
    shown.push_back(static_cast<int>(l));
  }
  j["links"] = links;
  Json objects = Json::array();
  for (const WorldObject& ob : cell.objects) {
    Json o = Json::object();
    o["name"] = ob.name;
    o["mesh"] = mesh_json(geometry_mesh(ob.geometry), ob.X_WO);
    objects.push_back(o);
  }
  j["objects"] = objects;
  std::vector<Eigen::VectorXd> frames;
  std::vector<double> frame_t;
  if (plan.timing) {
    // The animation: at most ~1000 frames, evenly in the samples.
    const std::size_t m = plan.samples.t.size(), stride = std::max<std::size_t>(1, (m + 999) / 1000);
    for (std::size_t i = 0; i < m; i += stride) {
      frames.push_back(plan.samples.q[i]);
      frame_t.push_back(plan.samples.t[i]);
    }
    if (m && (m - 1) % stride) {
      frames.push_back(plan.samples.q.back());
      frame_t.push_back(plan.samples.t.back());
    }
  } else {
    for (const SupportPointResult& p : plan.points) {
      if (!p.ik.configurations.empty()) {
        frames.push_back(p.ik.configurations.front().q);
        frame_t.push_back(0.0);
        break;
      }
    }
    if (frames.empty()) {
      frames.push_back(Eigen::VectorXd::Zero(n));
      frame_t.push_back(0.0);
    }
  }
  Json poses = Json::array();
  for (const Eigen::VectorXd& q : frames) {
    forward_kinematics(cell.robot, cell.group.to_full(q), kin);
    Json frame = Json::array();
    for (int l : shown) frame.push_back(matrix_json(kin.X_WL[static_cast<std::size_t>(l)]));
    poses.push_back(frame);
  }
  j["frame_times"] = Json(frame_t);
  j["frames"] = poses;
}

Json report_data(const Cell& cell, const Plan& plan, const CheckVerdict& verdict) {
  Json j = Json::object();
  j["cell"] = cell.name;
  j["file"] = cell.file;
  j["status"] = to_string(plan.status);
  j["joint_names"] = Json(cell.group.joint_names);
  Json v = Json::object();
  v["deployable"] = verdict.deployable;
  v["reasons"] = Json(verdict.reasons);
  v["text"] = verdict_text(verdict);
  v["joints"] = check_to_json(cell, plan, verdict)["joints"];  // check's records: margins in rad or m, `prismatic`
  j["verdict"] = v;
  j["diagnosis"] = Json(plan.diagnosis);
  j["warnings"] = Json(verdict.warnings);  // the one list: the plan's, the loader's and the verdict's

  j["support_points"] = report_points(plan);
  j["figures"] = report_figures(cell, plan);
  j["candidates"] = report_candidates(plan);
  add_report_series(j, cell, plan);
  if (plan.graph.num_layers() > 0) j["graph"] = report_graph(plan);
  j["arm_sections"] = report_arm_sections(cell, plan);
  j["curve"] = report_curve(cell, plan);
  j["workspace"] = report_workspace(cell);
  add_report_scene(j, cell, plan);
  return j;
}

}  // namespace

std::string three_js_dir() {
  std::error_code ec;  // a folder that cannot be looked into counts as one without three.js
  if (const char* env = std::getenv("CELLPLAN_THREE_DIR")) {
    if (fs::exists(fs::path(env) / "three.min.js", ec)) return env;
  }
  const std::string debian = "/usr/share/javascript/three";
  return fs::exists(fs::path(debian) / "three.min.js", ec) ? debian : std::string();
}

bool add_report(OutputFolder& out, const Cell& cell, const Plan& plan, const CheckVerdict& verdict) {
  const std::string three = three_js_dir();
  if (!three.empty()) {
    out.copy("three.min.js", (fs::path(three) / "three.min.js").string());
    out.copy("OrbitControls.js", (fs::path(three) / "examples/js/controls/OrbitControls.js").string());
  }
  out.add("report_data.js", "window.CELLPLAN_REPORT = " + dump_json(report_data(cell, plan, verdict), 0) + ";\n");
  out.add("report.html", detail::kReportHtml);
  return !three.empty();
}

}  // namespace cellplan
