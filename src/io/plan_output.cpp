#include "cellplan/plan_output.h"

#include <filesystem>
#include <iomanip>
#include <sstream>

#include "cellplan/atomic_file.h"
#include "cellplan/forward_kinematics.h"

namespace cellplan {

Json plan_to_json(const Cell& cell, const Plan& plan) {
  Json j = Json::object();
  j.set("cellplan", 1);
  j.set("cell", cell.name);
  j.set("status", to_string(plan.status));
  j.set("dof", cell.group.dof());
  j.set("joint_names", Json::array_of(cell.group.joint_names));
  j.set("tool_link", cell.robot.links[static_cast<std::size_t>(cell.group.tool_link)].name);
  j.set("seed", static_cast<long long>(cell.planner.seed));

  Json points = Json::array();
  for (std::size_t k = 0; k < plan.points.size(); ++k) {
    const SupportPointResult& r = plan.points[k];
    Json p = Json::object();
    p.set("label", r.point.label);
    p.set("lambda", r.point.lambda);
    p.set("position", Json(Eigen::VectorXd(r.point.target.p_WT)));
    if (r.point.target.R_WT) {
      Json R = Json::array();
      for (int row = 0; row < 3; ++row) R.push(Json(Eigen::VectorXd((*r.point.target.R_WT).row(row).transpose())));
      p.set("rotation", R);
    }
    p.set("inserted", r.point.inserted);
    Json configs = Json::array();
    Json singular = Json::array();
    for (const Configuration& c : r.ik.configurations) {
      configs.push(Json(c.q));
      singular.push(c.singular);
    }
    p.set("configurations", configs);
    p.set("singular", singular);
    p.set("local_searches", r.ik.local_searches);
    if (r.diagnosis) {
      Json d = Json::object();
      d.set("reason", r.diagnosis->reason == Unreachability::kOutsideWorkspace
                          ? "outside_workspace"
                          : "outside_joint_limits");
      d.set("message", r.diagnosis->message);
      p.set("unreachable", d);
    }
    points.push(p);
  }
  j.set("support_points", points);

  j.set("metric", to_string(cell.planner.metric));
  j.set("velocity_limits", Json(cell.planner.velocity_limits));
  if (cell.planner.metric == Metric::kEnergy) {
    j.set("energy_coefficients", Json(cell.planner.energy_coefficients));
  }
  if (plan.start_index) j.set("start_configuration", *plan.start_index);
  else j.set("start_configuration", Json());
  if (plan.path.found) {
    j.set("sequence", Json::array_of(plan.path.sequence));
    j.set("path_cost", plan.path.cost);
    Json qs = Json::array();
    for (std::size_t k = 0; k < plan.path.sequence.size(); ++k) {
      const double* q = plan.graph.config(static_cast<int>(k), plan.path.sequence[k]);
      qs.push(Json(Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(q, plan.graph.dof))));
    }
    j.set("sequence_configurations", qs);
  } else {
    j.set("sequence", Json());
    j.set("path_cost", Json());
  }
  j.set("diagnosis", Json::array_of(plan.diagnosis));

  Json t = Json::object();
  for (const StageTiming& s : plan.timings) t.set(s.stage, s.ms);
  j.set("timings_ms", t);
  return j;
}

void write_plan_outputs(const std::string& dir, const Cell& cell, const Plan& plan) {
  std::filesystem::create_directories(dir);
  write_file_atomically((std::filesystem::path(dir) / "plan.json").string(),
                        plan_to_json(cell, plan).dump());
}

std::string plan_summary(const Cell& cell, const Plan& plan) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(4);
  const int n = cell.group.dof();
  out << "cell " << cell.name << ": " << cell.support_points.size() << " support points, "
      << n << " joints (";
  for (int a = 0; a < n; ++a) out << (a ? ", " : "") << cell.group.joint_names[static_cast<std::size_t>(a)];
  out << "), metric " << to_string(cell.planner.metric) << "\n";
  for (std::size_t k = 0; k < plan.points.size(); ++k) {
    const SupportPointResult& r = plan.points[k];
    out << "  " << std::left << std::setw(5) << r.point.label << std::right
        << " lambda " << r.point.lambda << "  " << r.ik.configurations.size()
        << " configuration(s)";
    if (r.diagnosis) out << "  UNREACHABLE: " << r.diagnosis->message;
    out << "\n";
    for (std::size_t j = 0; j < r.ik.configurations.size(); ++j) {
      const bool chosen = plan.path.found && plan.path.sequence[k] == static_cast<int>(j);
      out << "      " << (chosen ? "*" : " ") << " j=" << j + 1 << "  q = [";
      const Eigen::VectorXd& q = r.ik.configurations[j].q;
      for (Eigen::Index a = 0; a < q.size(); ++a) out << (a ? ", " : "") << std::setw(8) << q[a];
      out << "]" << (r.ik.configurations[j].singular ? "  singular" : "") << "\n";
    }
  }
  if (plan.path.found) {
    out << "MINPATH sequence (configuration per point):";
    for (int j : plan.path.sequence) out << " " << j + 1;
    out << "\npath cost " << plan.path.cost
        << (cell.planner.metric == Metric::kTime ? " s (tau, sum of max |dq|/v_max)"
                                                 : " (rho, sum of |dq|/d)")
        << (plan.start_index ? ", start fixed at configuration " + std::to_string(*plan.start_index + 1)
                             : std::string(", free start"))
        << "\n";
  }
  for (const std::string& d : plan.diagnosis) out << "NOT PLANNED: " << d << "\n";
  return out.str();
}

}  // namespace cellplan
