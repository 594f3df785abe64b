#include "cellplan/output_records.h"

#include <cmath>

namespace cellplan {

void to_json(Json& j, const ContactReport& contact) {
  j = Json::object();
  j["body_a"] = contact.body_a;
  j["body_b"] = contact.body_b;
  j["distance"] = contact.distance;
  j["clearance"] = contact.clearance;
}

void to_json(Json& j, const TimedEvent& event) {
  j = Json::object();
  j["time"] = event.time;
  j["event"] = to_string(event.action);
  j["point"] = event.label;
  j["duration"] = event.duration;
}

void to_json(Json& j, const ReachabilityDiagnosis& diagnosis) {
  j = Json::object();
  j["reason"] = diagnosis.reason == Unreachability::kOutsideWorkspace     ? "outside_workspace"
                : diagnosis.reason == Unreachability::kOutsideJointLimits ? "outside_joint_limits"
                                                                          : "orientation_outside_joint_limits";
  j["message"] = diagnosis.message;
}

const char* support_point_kind(const SupportPoint& point) {
  return point.inserted ? "inserted" : point.curve == CurveKind::kTraced ? "proposed" : "given";
}

Json support_point_summary(const SupportPointResult& p, bool collision_checked) {
  Json o = Json::object();
  o["label"] = p.point.label;
  o["lambda"] = p.point.lambda;
  o["kind"] = support_point_kind(p.point);
  o["position"] = Json(Eigen::VectorXd(p.point.target.p_WT));
  o["reachable"] = !p.diagnosis.has_value();
  o["unreachable"] = p.diagnosis ? Json(*p.diagnosis) : Json();
  o["configurations"] = static_cast<int>(p.ik.configurations.size());
  o["collision_free"] = collision_checked ? Json(collision_free_count(p)) : Json();
  return o;
}

Json closest_approach_to_json(const ContactReport& contact, double time) {
  if (!std::isfinite(contact.distance)) return Json();
  Json j = contact;
  j["time"] = time;
  return j;
}

}  // namespace cellplan
