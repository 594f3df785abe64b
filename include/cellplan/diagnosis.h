// Why a plan did not succeed, in words an engineer can act on: which support point,
// which elementary motion, which bodies, which limit. Made from the stages' results.
#pragma once

#include <string>
#include <vector>

#include "cellplan/feasible_graph.h"
#include "cellplan/plan.h"

namespace cellplan {

/// "support point P6 (lambda = …) is unreachable: …" for every unreachable point (the
/// word "inserted" for inserted ones); empty when all are reachable.
std::vector<std::string> unreachable_points(const std::vector<SupportPointResult>& points);

/// No configuration sequence: the points whose every configuration collides (with every
/// pair in contact there, asked of `checker`, so that one run names all of them), the
/// blocked elementary motions with their bodies, and the verdict. checker null: not
/// collision-checked.
std::vector<std::string> no_sequence(const std::vector<SupportPointResult>& points, const FeasibleGraph& graph,
                                     FeasibilityChecker* checker);

/// "every configuration collides: A / B (in all 4 configurations, 2 mm apart at most), …"
/// from every colliding pair of each configuration of a point.
std::string all_configurations_collide(const SupportPointResult& point,
                                       const std::vector<std::vector<ContactReport>>& pairs_per_configuration);

/// Deviation insertion ran out of its budget (`insertions` made) between points k and k+1.
std::string deviation_budget_exhausted(const std::vector<SupportPointResult>& points, int insertions, int k,
                                       int max_insertions);

/// The delivered motion fails its check between points k and k+1 and no point may be
/// inserted.
std::string motion_check_failed(const std::vector<SupportPointResult>& points, int k, const std::string& why);

/// No candidate could be timed within the limits.
std::string timing_failed(const std::vector<std::string>& failures);

}  // namespace cellplan
