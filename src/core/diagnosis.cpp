#include "cellplan/diagnosis.h"

#include <sstream>

#include "cellplan/motion_check.h"

namespace cellplan {

std::vector<std::string> unreachable_points(const std::vector<SupportPointResult>& points) {
  std::vector<std::string> out;
  for (const SupportPointResult& p : points) {
    if (!p.diagnosis) continue;
    out.push_back(std::string(p.point.inserted ? "inserted " : "") + "support point " + p.point.label + " (lambda = " +
                  std::to_string(p.point.lambda) + ") is unreachable: " + p.diagnosis->message);
  }
  return out;
}

std::vector<std::string> no_sequence(const std::vector<SupportPointResult>& points, const FeasibleGraph& graph,
                                     bool collision_checked) {
  std::vector<std::string> out;
  for (const SupportPointResult& p : points) {
    bool all = !p.contacts.empty();
    for (const ContactReport& c : p.contacts) all = all && c.collision;
    if (all) {
      out.push_back("support point " + p.point.label + ": every configuration collides, e.g. " +
                    describe_contact(p.contacts.front()));
    }
  }
  for (const BlockedEdge& b : graph.blocked) {
    std::ostringstream o;
    o.precision(3);
    o << "elementary motion " << points[static_cast<std::size_t>(b.k)].point.label << " configuration " << b.j + 1 << " -> "
      << points[static_cast<std::size_t>(b.k + 1)].point.label << " configuration " << b.m + 1 << " collides at s = " << b.s
      << ": " << (b.contact.body_a.empty() ? std::string("not proven free (the continuous check reached its iteration cap)")
                                           : describe_contact(b.contact));
    out.push_back(o.str());
  }
  out.push_back(collision_checked ? "no collision-free configuration sequence connects the support points"
                                  : "no configuration sequence connects the support points");
  return out;
}

std::string deviation_budget_exhausted(const Plan& plan, int k, int max_insertions) {
  std::ostringstream o;
  o << "the motion still deviates from C by more than planner.max_deviation after " << plan.insertions
    << " inserted support points (planner.max_insertions = " << max_insertions << "), between "
    << plan.points[static_cast<std::size_t>(k)].point.label << " and " << plan.points[static_cast<std::size_t>(k + 1)].point.label;
  return o.str();
}

std::string motion_check_failed(const Plan& plan, int k, const std::string& why) {
  return "the timed motion between " + plan.points[static_cast<std::size_t>(k)].point.label + " and " +
         plan.points[static_cast<std::size_t>(k + 1)].point.label + " fails its check (" + why +
         ") and no more support points may be inserted";
}

std::string timing_failed(const std::vector<std::string>& failures) {
  std::string s = "no candidate sequence can be timed within the limits";
  if (!failures.empty()) s += ": " + failures.front();
  return s;
}

}  // namespace cellplan
