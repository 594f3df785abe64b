// Work split over threads: every index once, errors passed on, and the plan the same bit
// for bit on any number of threads.
#include "cellplan/parallel.h"

#include <atomic>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "cellplan/cell_loader.h"
#include "cellplan/collision_scene.h"
#include "cellplan/plan_output.h"
#include "cellplan/pipeline.h"
#include "cellplan/support_curve_proposal.h"
#include "test_support.h"

namespace cellplan {
namespace {

TEST(ParallelFor, VisitsEveryIndexOnceInContiguousBlocks) {
  for (std::size_t n : {0u, 1u, 2u, 7u, 100u}) {
    for (int threads : {1, 2, 3, 8}) {
      std::vector<std::atomic<int>> seen(n);
      std::vector<int> worker_of(n, -1);
      parallel_for(n, threads, [&](std::size_t begin, std::size_t end, int worker) {
        EXPECT_LE(begin, end);
        EXPECT_LT(worker, threads);
        for (std::size_t i = begin; i < end; ++i) {
          ++seen[i];
          worker_of[i] = worker;
        }
      });
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(seen[i].load(), 1) << "n " << n << " threads " << threads << " index " << i;
        if (i > 0) {
          EXPECT_LE(worker_of[i - 1], worker_of[i]) << "blocks are contiguous and in order";
        }
      }
    }
  }
}

TEST(ParallelFor, PassesOnTheErrorOfTheLowestBlock) {
  try {
    parallel_for(10, 3, [&](std::size_t begin, std::size_t, int worker) {
      if (worker >= 1) throw std::runtime_error("block at " + std::to_string(begin));
    });
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "block at 3");
  }
}

std::string plan_text(Cell cell, int threads) {
  cell.planner.threads = threads;
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  Plan plan = plan_task(cell, &checker);
  plan.collision.distance_queries = checker.distance_queries();
  std::string text = dump_json(plan_to_json(cell, plan));
  return text.substr(0, text.find("\"timings_ms\""));  // wall-clock times differ, nothing else may
}

TEST(Threads, TheNumberOfThreadsDoesNotChangeThePlan) {
  // The seam (analytic ELMO on every point at once, node checks and candidate timings
  // split) on its first 40 points, and the paper's cell (numeric ELMO with continuation,
  // node checks split).
  Cell seam = load_cell(testing::source_path("cells/kr6_seam_900.yaml"));
  seam.support_points.resize(40);
  const Cell& paper = testing::paper_cell();
  for (const Cell* cell : {static_cast<const Cell*>(&seam), &paper}) {
    const std::string one = plan_text(*cell, 1);
    ASSERT_EQ(testing::parse_json(one + "\"end\": 0}")["status"], "success") << cell->name;
    // Under the sanitizers two threads only (each plan there takes some 25 s).
    for (int threads : {2, 3, 5}) {
      if (testing::sanitized() && threads != 2) continue;
      EXPECT_EQ(one, plan_text(*cell, threads)) << cell->name << " on " << threads << " threads";
    }
  }
}

}  // namespace
}  // namespace cellplan
