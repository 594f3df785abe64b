// A cell planned `repetitions` times (plan_with_checks, as the CLI plans it): the last
// plan and the median wall time, for the studies that compare variants side by side.
#pragma once

#include <algorithm>
#include <chrono>
#include <vector>

#include "cellplan/pipeline.h"

namespace cellplan::bench {

inline Plan timed_plan(const Cell& cell, int repetitions, double& median_s) {
  std::vector<double> wall;
  Plan plan;
  for (int r = 0; r < repetitions; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    plan = plan_with_checks(cell);
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(wall.begin(), wall.end());
  median_s = wall[wall.size() / 2];
  return plan;
}

}  // namespace cellplan::bench
