// The timed selection: which configuration sequence of Γ_L is planned. MINPATH's τ/ρ
// optimum is only a proxy for time (SPEC, "τ is only a proxy"), so the k best sequences
// of Γ_L and the pure configuration sequences are timed and the fastest that respects
// task.start and is collision-free is chosen (selection: timed); selection: proxy plans
// MINPATH's optimum, the paper's way.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cellplan/cell.h"
#include "cellplan/feasible_graph.h"
#include "cellplan/plan.h"
#include "cellplan/timing.h"

namespace cellplan {

/// The configurations of a sequence of Γ_L, one per layer.
std::vector<Eigen::VectorXd> sequence_configurations(const ConfigurationGraph& graph, const std::vector<int>& sequence);

/// One sequence of Γ_L timed as the run's options say.
TimingResult time_sequence(const PlanningProblem& problem, const ConfigurationGraph& graph, const std::vector<int>& sequence,
                           TimingDetail detail = TimingDetail::kFull, const MotionStops* stops = nullptr);

struct CandidateSelection {
  std::vector<CandidateTiming> candidates;  ///< in the order timed
  int chosen = -1;                          ///< index into candidates; −1: none could be timed
  int pruned = 0;   ///< k-best sequences whose (3.1) time could not beat the best duration
  std::vector<std::string> timing_failures;  ///< candidates the limits do not allow, and why
};

/// Times the candidates in order — MINPATH's optimum, the pure configuration sequences,
/// then the k best — and chooses. A k-best sequence whose (3.1) time (a lower bound of
/// any timing) is not below the best duration so far is pruned before any check; one
/// timed slower than the best is reported without its edges being checked; only a
/// faster one is collision-checked (cached in the graph) and may win.
CandidateSelection select_candidate(const PlanningProblem& problem, FeasibleGraph& graph, const MinPathResult& minpath,
                                    std::optional<int> start, const EdgeMetric& metric, FeasibilityChecker* checker,
                                    const MotionStops* stops = nullptr);

}  // namespace cellplan
