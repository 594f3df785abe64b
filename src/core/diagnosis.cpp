#include "cellplan/diagnosis.h"

#include <algorithm>
#include <sstream>

#include "cellplan/holding.h"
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

std::string all_configurations_collide(const SupportPointResult& point,
                                       const std::vector<std::vector<ContactReport>>& pairs_per_configuration) {
  // Each pair once, in the order first met, with the configurations it blocks.
  struct Seen {
    std::string a, b;
    int configurations = 0;
    double distance = 0;  // the largest distance among them (m): how far from touching
  };
  std::vector<Seen> seen;
  for (const std::vector<ContactReport>& pairs : pairs_per_configuration) {
    for (const ContactReport& c : pairs) {
      auto it = std::find_if(seen.begin(), seen.end(), [&](const Seen& s) { return s.a == c.body_a && s.b == c.body_b; });
      if (it == seen.end()) {
        seen.push_back({c.body_a, c.body_b, 0, c.distance});
        it = seen.end() - 1;
      }
      ++it->configurations;
      it->distance = std::max(it->distance, c.distance);
    }
  }
  const std::size_t n = pairs_per_configuration.size();
  std::ostringstream o;
  o << "support point " << point.point.label << ": every configuration collides: ";
  for (std::size_t i = 0; i < seen.size(); ++i) {
    const Seen& s = seen[i];
    o << (i ? "; " : "") << s.a << " / " << s.b << " (in " << (static_cast<std::size_t>(s.configurations) == n ? "all " : "")
      << s.configurations << " of " << n << " configurations"
      << (s.distance > 0 ? ", within the clearance" : ", touching") << ")";
  }
  return o.str();
}

std::vector<std::string> no_sequence(const std::vector<SupportPointResult>& points, const FeasibleGraph& graph,
                                     FeasibilityChecker* checker) {
  std::vector<std::string> out;
  for (const SupportPointResult& p : points) {
    bool all = !p.contacts.empty();
    for (const ContactReport& c : p.contacts) all = all && c.collision;
    if (!all) continue;
    std::vector<std::vector<ContactReport>> pairs;
    const Holding holding = node_holding(p.point);
    for (std::size_t j = 0; j < p.ik.configurations.size(); ++j) {
      pairs.push_back(checker ? checker->colliding_pairs(p.ik.configurations[j].q, holding) : std::vector<ContactReport>{});
      if (pairs.back().empty() && j < p.contacts.size()) pairs.back().push_back(p.contacts[j]);
    }
    out.push_back(all_configurations_collide(p, pairs));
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
  out.push_back(checker ? "no collision-free configuration sequence connects the support points"
                                  : "no configuration sequence connects the support points");
  return out;
}

std::string deviation_budget_exhausted(const std::vector<SupportPointResult>& points, int insertions, int k,
                                       int max_insertions) {
  std::ostringstream o;
  o << "the motion still deviates from C by more than planner.max_deviation after " << insertions
    << " inserted support points (planner.max_insertions = " << max_insertions << "), between "
    << points[static_cast<std::size_t>(k)].point.label << " and " << points[static_cast<std::size_t>(k + 1)].point.label;
  return o.str();
}

std::string motion_check_failed(const std::vector<SupportPointResult>& points, int k, const std::string& why) {
  return "the timed motion between " + points[static_cast<std::size_t>(k)].point.label + " and " +
         points[static_cast<std::size_t>(k + 1)].point.label + " fails its check (" + why +
         ") and no more support points may be inserted";
}

std::string timing_failed(const std::vector<std::string>& failures) {
  std::string s = "no candidate sequence can be timed within the limits";
  if (!failures.empty()) s += ": " + failures.front();
  return s;
}

}  // namespace cellplan
