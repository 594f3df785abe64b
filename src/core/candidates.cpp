#include "cellplan/candidates.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "cellplan/parallel.h"

namespace cellplan {

std::string describe(const CandidateTiming& c, bool collision_checked) {
  std::string s;
  switch (c.kind) {
    case CandidateKind::kMinPath: s = "minpath"; break;
    case CandidateKind::kKBest: s = "k-best #" + std::to_string(c.rank); break;
    case CandidateKind::kPureConfiguration: s = "pure configuration " + std::to_string(c.rank); break;
  }
  if (!c.edges_checked && collision_checked) {
    s += c.respects_start ? " (slower; edges not collision-checked)" : " (edges not collision-checked)";
  }
  return s;
}

std::vector<Eigen::VectorXd> sequence_configurations(const ConfigurationGraph& graph, const std::vector<int>& seq) {
  std::vector<Eigen::VectorXd> q;
  q.reserve(seq.size());
  for (std::size_t k = 0; k < seq.size(); ++k) {
    q.push_back(Eigen::Map<const Eigen::VectorXd>(graph.config(static_cast<int>(k), seq[k]), graph.dof));
  }
  return q;
}

TimingResult time_sequence(const PlanningProblem& problem, const ConfigurationGraph& graph, const std::vector<int>& sequence,
                           TimingDetail detail, const MotionStops* stops) {
  return time_configurations(problem, sequence_configurations(graph, sequence), detail, stops);
}

namespace {

struct Proposal {
  std::vector<int> sequence;
  CandidateKind kind;
  int rank;
};

}  // namespace

CandidateSelection select_candidate(const PlanningProblem& problem, FeasibleGraph& fg, const MinPathResult& minpath,
                                    std::optional<int> start, const EdgeMetric& metric, FeasibilityChecker* checker,
                                    const MotionStops* stops) {
  const PlannerOptions& opt = problem.planner;
  const ConfigurationGraph& graph = fg.graph;
  const bool timed = opt.selection == Selection::kTimed;
  // Always timed: MINPATH's optimum and the pure configuration sequences.
  std::vector<Proposal> always{{minpath.sequence, timed ? CandidateKind::kKBest : CandidateKind::kMinPath, 1}};
  std::vector<Proposal> ranked;
  if (timed) {
    int rank = 1;
    for (RankedPath& p : k_best_paths(graph, metric, start, opt.candidates, &fg.mask)) {
      if (rank++ == 1 && p.sequence == minpath.sequence) continue;
      ranked.push_back({std::move(p.sequence), CandidateKind::kKBest, rank - 1});
    }
  }
  // Only where every point has the same few configurations does "configuration j
  // throughout" name one arm branch (the paper's case); else there are none.
  int pure_count = graph.layer_size(0);
  for (int k = 0; k < graph.num_layers(); ++k) {
    if (graph.layer_size(k) != graph.layer_size(0)) pure_count = 0;
  }
  if (pure_count > 8) pure_count = 0;
  std::vector<bool> pure_edges_checked;
  for (int j = 0; j < pure_count; ++j) {
    std::vector<int> pure(static_cast<std::size_t>(graph.num_layers()), j);
    if (pure == minpath.sequence) continue;
    // One that violates the fixed start is timed for the comparison but never chosen,
    // so its edges are not collision-checked.
    const bool violates_start = start && j != *start;
    if (violates_start || fg.sequence_free(pure, checker)) {
      always.push_back({pure, CandidateKind::kPureConfiguration, j + 1});
      ranked.erase(std::remove_if(ranked.begin(), ranked.end(), [&](const Proposal& p) { return p.sequence == pure; }),
                   ranked.end());
    }
  }

  CandidateSelection sel;
  double best = HUGE_VAL;
  auto add = [&](const Proposal& p, const TimingResult& t, bool edges_checked) {
    CandidateTiming c;
    c.sequence = p.sequence;
    c.kind = p.kind;
    c.rank = p.rank;
    c.path_cost = path_cost(graph, metric, p.sequence);
    c.respects_start = !start || p.sequence.front() == *start;
    c.edges_checked = edges_checked && (c.respects_start || !checker);
    c.time_scale_duration = t.initial_time_scale.empty() ? 0.0 : t.initial_time_scale.back();
    c.duration = t.duration;
    c.stretch_iterations = t.sotos.stretch_iterations;
    if (c.respects_start) best = std::min(best, c.duration);
    sel.candidates.push_back(std::move(c));
  };
  // The timings are computed on the run's threads, the choice is made in the order
  // below from them: the same selection on any number of threads. A ranked candidate
  // whose lower bound cannot beat the best of `always` is never timed; one pruned later
  // by a better ranked candidate may have been timed for nothing (the price of threads).
  const int threads = worker_threads(opt.threads);
  auto time_all = [&](const std::vector<const Proposal*>& todo) {
    std::vector<TimingResult> out(todo.size());
    parallel_for(todo.size(), threads, [&](std::size_t begin, std::size_t end, int) {
      for (std::size_t i = begin; i < end; ++i) out[i] = time_sequence(problem, graph, todo[i]->sequence, TimingDetail::kRanking, stops);
    });
    return out;
  };
  std::vector<const Proposal*> todo;
  for (const Proposal& p : always) todo.push_back(&p);
  std::vector<TimingResult> always_timed = time_all(todo);
  auto timing_of = [&](const Proposal& p, TimingResult t) {
    if (!t.ok) {
      CandidateTiming c;
      c.kind = p.kind;
      c.rank = p.rank;
      sel.timing_failures.push_back(describe(c, false) + ": " + t.message);
    }
    return t;
  };
  for (std::size_t i = 0; i < always.size(); ++i) {
    const TimingResult t = timing_of(always[i], std::move(always_timed[i]));
    if (t.ok) add(always[i], t, !(start && always[i].sequence.front() != *start));
  }
  std::vector<double> lower_bound(ranked.size());
  todo.clear();
  std::vector<std::size_t> slot(ranked.size(), SIZE_MAX);
  for (std::size_t i = 0; i < ranked.size(); ++i) {
    lower_bound[i] = initial_time_scale(sequence_configurations(graph, ranked[i].sequence), opt.velocity_limits).back();
    if (lower_bound[i] < best) {
      slot[i] = todo.size();
      todo.push_back(&ranked[i]);
    }
  }
  std::vector<TimingResult> ranked_timed = time_all(todo);
  for (std::size_t i = 0; i < ranked.size(); ++i) {
    const Proposal& p = ranked[i];
    if (lower_bound[i] >= best) {
      ++sel.pruned;
      continue;
    }
    // Time it first: only a candidate faster than the best so far can be chosen, so only
    // then are its edges collision-checked (a slower one is reported unchecked).
    const TimingResult t = timing_of(p, std::move(ranked_timed[slot[i]]));
    if (!t.ok) continue;
    if (t.duration >= best) {
      add(p, t, false);
      continue;
    }
    if (!fg.sequence_free(p.sequence, checker)) continue;
    add(p, t, true);
  }
  if (sel.candidates.empty()) return sel;
  int chosen = -1;
  for (std::size_t i = 0; i < sel.candidates.size(); ++i) {
    const CandidateTiming& c = sel.candidates[i];
    if (!c.respects_start) continue;
    if (!timed) {
      if (c.kind == CandidateKind::kMinPath) {
        chosen = static_cast<int>(i);
        break;
      }
      continue;
    }
    if (chosen < 0 || c.duration < sel.candidates[static_cast<std::size_t>(chosen)].duration) chosen = static_cast<int>(i);
  }
  sel.chosen = chosen;
  if (chosen >= 0) {
    const double T = sel.candidates[static_cast<std::size_t>(chosen)].duration;
    for (CandidateTiming& c : sel.candidates) c.gain = T > 0 ? (c.duration - T) / T : 0.0;
  }
  return sel;
}

}  // namespace cellplan
