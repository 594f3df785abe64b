#include "cellplan/report.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cellplan/output_folder.h"
#include "cellplan/check_report.h"
#include "cellplan/curve_deviation.h"
#include "cellplan/forward_kinematics.h"
#include "cellplan/json.h"
#include "cellplan/triangle_mesh.h"
#include "cellplan/workspace.h"

namespace cellplan {
namespace detail {
extern const char* const kReportHtml;  // report_html.cpp
}  // namespace detail
namespace {

namespace fs = std::filesystem;

Json matrix_json(const Pose& X) {  // column-major, as THREE.Matrix4.fromArray reads it
  Json a = Json::array();
  const Eigen::Matrix4d M = X.matrix();
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) a.push(M(r, c));
  }
  return a;
}

Json mesh_json(const TriangleMesh& m, const Pose& X) {
  Json v = Json::array(), t = Json::array();
  for (const Eigen::Vector3d& p : m.vertices) {
    const Eigen::Vector3d q = X * p;
    v.push(q.x());
    v.push(q.y());
    v.push(q.z());
  }
  for (const Eigen::Vector3i& f : m.triangles) {
    t.push(f[0]);
    t.push(f[1]);
    t.push(f[2]);
  }
  Json o = Json::object();
  o.set("vertices", v);
  o.set("triangles", t);
  return o;
}

Json series(const std::vector<Eigen::VectorXd>& v, int a) {
  Json s = Json::array();
  for (const Eigen::VectorXd& x : v) s.push(x[a]);
  return s;
}

Json report_data(const Cell& cell, const Plan& plan) {
  const int n = cell.group.dof();
  Json j = Json::object();
  j.set("cell", cell.name);
  j.set("file", cell.file);
  j.set("status", to_string(plan.status));
  j.set("joint_names", Json::array_of(cell.group.joint_names));
  const CheckVerdict verdict = check_verdict(cell, plan);
  Json v = Json::object();
  v.set("deployable", verdict.deployable);
  v.set("reasons", Json::array_of(verdict.reasons));
  Json joints = Json::array();
  for (std::size_t a = 0; a < verdict.joints.size(); ++a) {
    Json o = Json::object();
    o.set("joint", cell.group.joint_names[a]);
    o.set("margin_to_lower", verdict.joints[a].to_lower);
    o.set("margin_to_upper", verdict.joints[a].to_upper);
    o.set("velocity_ratio", verdict.joints[a].velocity_ratio);
    o.set("torque_ratio", verdict.joints[a].torque_ratio);
    joints.push(o);
  }
  v.set("joints", joints);
  j.set("verdict", v);
  j.set("diagnosis", Json::array_of(plan.diagnosis));
  j.set("warnings", Json::array_of(plan.warnings));

  // Support points and their configurations.
  Json pts = Json::array();
  for (const SupportPointResult& p : plan.points) {
    Json o = Json::object();
    o.set("label", p.point.label);
    o.set("lambda", p.point.lambda);
    o.set("kind", p.point.inserted ? "inserted" : p.point.proposed ? "proposed" : "given");
    o.set("position", Json(Eigen::VectorXd(p.point.target.p_WT)));
    o.set("reachable", !p.diagnosis.has_value());
    o.set("reason", p.diagnosis ? Json(p.diagnosis->message) : Json());
    o.set("configurations", static_cast<int>(p.ik.configurations.size()));
    Json feasible = Json::array();
    for (std::size_t k = 0; k < p.ik.configurations.size(); ++k) feasible.push(collision_free(p, k));
    o.set("feasible", feasible);
    pts.push(o);
  }
  j.set("support_points", pts);

  // Key figures.
  Json fig = Json::object();
  fig.set("cycle_time", plan.timing ? Json(plan.timing->trajectory.duration()) : Json());
  double best_gain = 0;
  for (const CandidateTiming& c : plan.candidates) best_gain = std::max(best_gain, c.gain);
  fig.set("gain_over_alternatives", plan.candidates.size() > 1 ? Json(best_gain) : Json());
  fig.set("peak_torque", plan.timing ? Json(plan.dynamics.peak_torque) : Json());
  fig.set("effort_limits", Json(cell.group.limits.effort()));
  fig.set("min_clearance", std::isfinite(plan.collision.min_clearance.distance) ? Json(plan.collision.min_clearance.distance) : Json());
  fig.set("min_clearance_bodies", plan.collision.min_clearance.body_a.empty() ? Json()
                                                                           : Json(plan.collision.min_clearance.body_a + " / " + plan.collision.min_clearance.body_b));
  Json timings = Json::object();
  for (const StageTiming& t : plan.timings) timings.set(t.stage, t.ms);
  fig.set("timings_ms", timings);
  fig.set("insertions", plan.insertions);
  j.set("figures", fig);
  Json cands = Json::array();
  for (std::size_t i = 0; i < plan.candidates.size(); ++i) {
    Json o = Json::object();
    o.set("kind", describe(plan.candidates[i], plan.collision.checked));
    o.set("duration", plan.candidates[i].duration);
    o.set("gain", plan.candidates[i].gain);
    o.set("chosen", static_cast<int>(i) == plan.chosen_candidate);
    cands.push(o);
  }
  j.set("candidates", cands);

  // Time series and limits.
  if (plan.timing) {
    Json ts = Json::object();
    ts.set("t", Json::array_of(plan.samples.t));
    Json q = Json::array(), qd = Json::array(), qdd = Json::array(), tau = Json::array();
    for (int a = 0; a < n; ++a) {
      q.push(series(plan.samples.q, a));
      qd.push(series(plan.samples.qd, a));
      qdd.push(series(plan.samples.qdd, a));
      tau.push(series(plan.samples.torque, a));
    }
    ts.set("q", q);
    ts.set("qd", qd);
    ts.set("qdd", qdd);
    ts.set("tau", tau);
    ts.set("knots", Json::array_of(plan.timing->knot_of_support_point));
    ts.set("lower", Json(cell.group.limits.lower()));
    ts.set("upper", Json(cell.group.limits.upper()));
    ts.set("v_max", Json(cell.planner.velocity_limits));
    ts.set("a_max", cell.planner.timing.acceleration_limits ? Json(*cell.planner.timing.acceleration_limits) : Json());
    ts.set("effort", Json(cell.group.limits.effort()));
    j.set("trajectory", ts);
    // The time-optimal timing's phase plane: ṡ(s) against the maximum velocity curve,
    // with the support points' path parameters.
    const TimingResult& tm = *plan.timing;
    if (tm.method == TimingMethod::kTopp && tm.path && !tm.phase.s.empty()) {
      Json ph = Json::object();
      ph.set("s", Json::array_of(tm.phase.s));
      ph.set("sd", Json::array_of(tm.phase.sd));
      ph.set("sd_max", Json::array_of(tm.phase.sd_max));
      if (!tm.phase.smoothed_s.empty()) {
        ph.set("smoothed_s", Json::array_of(tm.phase.smoothed_s));
        ph.set("smoothed_sd", Json::array_of(tm.phase.smoothed_sd));
      }
      std::vector<double> knots;
      for (int k : tm.path_knot_of_support_point) knots.push_back(tm.path->s[static_cast<std::size_t>(k)]);
      ph.set("knots", Json::array_of(knots));
      j.set("phase", ph);
    }
  }

  // Γ_L: layers, node feasibility, edge states, MINPATH and the planned sequence.
  if (plan.graph.num_layers() > 0) {
    Json g = Json::object();
    Json sizes = Json::array();
    for (int k = 0; k < plan.graph.num_layers(); ++k) sizes.push(plan.graph.layer_size(k));
    g.set("layer_sizes", sizes);
    Json edges = Json::array();
    std::size_t e = 0;
    for (int k = 0; k + 1 < plan.graph.num_layers(); ++k) {
      for (int a = 0; a < plan.graph.layer_size(k); ++a) {
        for (int b = 0; b < plan.graph.layer_size(k + 1); ++b, ++e) {
          const int state = e < plan.edge_state.size() ? static_cast<int>(plan.edge_state[e]) : 0;
          edges.push(Json::array_of(std::vector<int>{k, a, b, state}));
        }
      }
    }
    g.set("edges", edges);
    g.set("minpath", plan.minpath.found ? Json::array_of(plan.minpath.sequence) : Json());
    g.set("planned", plan.path.found ? Json::array_of(plan.path.sequence) : Json());
    j.set("graph", g);
  }

  // The configurations in the r–ζ plane (Bild 10): link origins of the chain.
  KinematicsData kin(cell.robot);
  std::vector<int> chain_links{cell.robot.root_link};
  for (int jt : cell.group.chain_joints) chain_links.push_back(cell.robot.joints[static_cast<std::size_t>(jt)].child_link);
  Json arms = Json::array();
  for (int k = 0; k < plan.graph.num_layers(); ++k) {
    Json layer = Json::array();
    for (int c = 0; c < plan.graph.layer_size(k); ++c) {
      forward_kinematics(cell.robot, cell.group.to_full(Eigen::Map<const Eigen::VectorXd>(plan.graph.config(k, c), plan.graph.dof)), kin);
      Json poly = Json::array();
      for (int l : chain_links) {
        const Eigen::Vector3d p = kin.X_WL[static_cast<std::size_t>(l)].translation();
        poly.push(Json::array_of(std::vector<double>{std::hypot(p.x(), p.y()), p.z()}));
      }
      layer.push(poly);
    }
    arms.push(layer);
  }
  j.set("arm_sections", arms);

  // The curve C (given, inserted and proposed points, and its stretches).
  Json curve = Json::array();
  for (std::size_t k = 0; k + 1 < plan.points.size(); ++k) {
    for (int i = 0; i < 8; ++i) {
      const PoseTarget t = curve_target(cell, plan.points[k].point, plan.points[k + 1].point, i / 8.0);
      curve.push(Json(Eigen::VectorXd(t.p_WT)));
    }
  }
  if (!plan.points.empty()) curve.push(Json(Eigen::VectorXd(plan.points.back().point.target.p_WT)));
  j.set("curve", curve);

  // The workspace section of the guided point.
  WorkspaceOptions wo;
  wo.samples = 20000;
  wo.resolution = 0.01;
  wo.seed = cell.planner.seed;
  const Workspace w = sample_workspace(cell.robot, cell.group, wo);
  Json ws = Json::object();
  ws.set("r_min", w.r_min);
  ws.set("zeta_min", w.zeta_min);
  ws.set("resolution", w.resolution);
  Json cells = Json::array();
  for (const auto& col : w.occupied) cells.push(Json::array_of(std::vector<int>(col.begin(), col.end())));
  ws.set("cells", cells);
  j.set("workspace", ws);

  // 3-D: meshes of the links (in their link frames) and objects (in the world), and the
  // link poses along the motion (or at a first configuration when not planned).
  Json links = Json::array();
  std::vector<int> shown;
  for (std::size_t l = 0; l < cell.robot.links.size(); ++l) {
    const Link& link = cell.robot.links[l];
    if (link.collision.empty()) continue;
    Json o = Json::object();
    o.set("name", link.name);
    Json meshes = Json::array();
    for (const Geometry& g : link.collision) meshes.push(mesh_json(geometry_mesh(g), g.X_LG));
    o.set("meshes", meshes);
    links.push(o);
    shown.push_back(static_cast<int>(l));
  }
  j.set("links", links);
  Json objects = Json::array();
  for (const WorldObject& ob : cell.objects) {
    Json o = Json::object();
    o.set("name", ob.name);
    o.set("mesh", mesh_json(geometry_mesh(ob.geometry), ob.X_WO));
    objects.push(o);
  }
  j.set("objects", objects);
  std::vector<Eigen::VectorXd> frames;
  std::vector<double> frame_t;
  if (plan.timing) {
    frames = plan.samples.q;
    frame_t = plan.samples.t;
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
    for (int l : shown) frame.push(matrix_json(kin.X_WL[static_cast<std::size_t>(l)]));
    poses.push(frame);
  }
  j.set("frame_times", Json::array_of(frame_t));
  j.set("frames", poses);
  return j;
}


}  // namespace

std::string three_js_dir() {
  if (const char* env = std::getenv("CELLPLAN_THREE_DIR")) {
    if (fs::exists(fs::path(env) / "three.min.js")) return env;
  }
  const std::string debian = "/usr/share/javascript/three";
  return fs::exists(fs::path(debian) / "three.min.js") ? debian : std::string();
}

bool add_report(OutputFolder& out, const Cell& cell, const Plan& plan) {
  const std::string three = three_js_dir();
  if (!three.empty()) {
    out.copy("three.min.js", (fs::path(three) / "three.min.js").string());
    out.copy("OrbitControls.js", (fs::path(three) / "examples/js/controls/OrbitControls.js").string());
  }
  out.add("report_data.js", "window.CELLPLAN_REPORT = " + report_data(cell, plan).dump(0) + ";\n");
  out.add("report.html", detail::kReportHtml);
  return !three.empty();
}

}  // namespace cellplan
