// The paper's example (section 5): Bild 11 (ELMO results and edge costs R) and
// Bild 12 (the time-optimal MINPATH), compared with the printed tables in
// ../shared/paper/ (machine-readable copies with the OCR corrections of SPEC.md).
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "cellplan/configuration_graph.h"
#include "cellplan/candidates.h"
#include "cellplan/planner.h"
#include "test_support.h"

namespace cellplan {
namespace {

/// Half a unit in the last of the five printed significant digits of "m,mmmm EE"
/// (the paper's format: mantissa with a decimal comma, then the exponent).
double printed_half_ulp(const std::string& printed) {
  // The exponent is the last two characters with their sign ("00", "-01", "-02").
  const auto sp = printed.find_last_of(" -");
  const int exponent = std::atoi(printed.c_str() + sp);
  return 0.5 * std::pow(10.0, exponent - 4);
}

const Plan& paper_plan() {
  static const Plan plan = plan_cell(testing::paper_cell());
  return plan;
}

TEST(PaperExample, ElmoReproducesBild11) {
  const Plan& plan = paper_plan();
  const auto table = testing::read_csv(testing::paper_path("bild11_elmo.csv"));
  const int c_config = table.column("config"), c_k = table.column("k"),
            c_joint = table.column("joint"), c_printed = table.column("printed"),
            c_reading = table.column("reading");
  ASSERT_EQ(table.rows.size(), 88u);
  double worst_q123 = 0, worst_q4 = 0;
  for (const auto& row : table.rows) {
    const int config = std::stoi(row[static_cast<std::size_t>(c_config)]);
    const int k = std::stoi(row[static_cast<std::size_t>(c_k)]);
    const int joint = std::stoi(row[static_cast<std::size_t>(c_joint)]);
    const double reading = std::stod(row[static_cast<std::size_t>(c_reading)]);
    const auto& configs = plan.points[static_cast<std::size_t>(k - 1)].ik.configurations;
    ASSERT_EQ(configs.size(), 2u) << "P" << k;
    const double ours = configs[static_cast<std::size_t>(config - 1)].q[joint - 1];
    const double dev = std::abs(ours - reading);
    if (joint == 4) {
      // The printed q4 run about 1.1e-4 below the exact values throughout (a rounded
      // 3pi/2 in the original program, probably): compare to 3e-4.
      EXPECT_LT(dev, 3e-4) << "config " << config << " P" << k << " q4";
      worst_q4 = std::max(worst_q4, dev);
    } else if (config == 2 && ((k == 2 && joint <= 3) || (k == 3 && joint == 2))) {
      // Known exceptions: configuration 2 at P2 (q2, q3) and P3 (q2), near q2 = 0,
      // differ from the exact solution (ours, and the closed form) by 1.4e-5,
      // 7.7e-5 and 2.6e-6, i.e. 1.5 to 3 units of the last printed digit: the
      // paper's Gauss-Seidel search stopped at F < eps before the fifth digit
      // settled. Compared to 1e-4.
      EXPECT_LT(dev, 1e-4) << "config " << config << " P" << k << " q" << joint;
    } else {
      // Five significant digits printed: agree to half a unit in the last one (plus
      // a hair for the rounding of the paper's own arithmetic).
      const double tol = printed_half_ulp(row[static_cast<std::size_t>(c_printed)]) + 1e-6;
      EXPECT_LT(dev, tol) << "config " << config << " P" << k << " q" << joint << ": ours "
                          << ours << ", printed " << reading;
      worst_q123 = std::max(worst_q123, dev);
    }
  }
  RecordProperty("worst_q123_deviation", std::to_string(worst_q123));
  RecordProperty("worst_q4_deviation", std::to_string(worst_q4));
}

TEST(PaperExample, EdgeCostsReproduceTheRValuesOfBild11) {
  const Cell& cell = testing::paper_cell();
  const Plan& plan = paper_plan();
  const EdgeMetric tau = make_edge_metric(Metric::kTime, cell.planner.velocity_limits,
                                          cell.planner.energy_coefficients);
  const auto table = testing::read_csv(testing::paper_path("bild11_R.csv"));
  const int c_k = table.column("k"), c_j = table.column("j"), c_m = table.column("m"),
            c_value = table.column("printed_value"), c_note = table.column("note");
  ASSERT_EQ(table.rows.size(), 38u);  // R[1,1,1] and R[1,1,2] are missing from the OCR
  for (const auto& row : table.rows) {
    const int k = std::stoi(row[static_cast<std::size_t>(c_k)]);
    int j = std::stoi(row[static_cast<std::size_t>(c_j)]);
    int m = std::stoi(row[static_cast<std::size_t>(c_m)]);
    double printed = std::stod(row[static_cast<std::size_t>(c_value)]);
    const std::string& note = row[static_cast<std::size_t>(c_note)];
    if (note.find("swapped") != std::string::npos) j = m = (j == 1 ? 2 : 1);  // 11 <-> 22
    if (note.find("ocr1") != std::string::npos) printed = 3.6693;              // R[8,1,2]
    const double ours = tau(plan.graph.config(k - 1, j - 1), plan.graph.config(k, m - 1));
    // Five printed digits; the original's q4 offset cancels in differences.
    EXPECT_NEAR(ours, printed, 1.5e-4 * std::max(1.0, printed))
        << "R[" << k << "," << j << "," << m << "]";
  }
}

TEST(PaperExample, MinpathFromStartLevel1KeepsConfiguration1_Bild12) {
  const Plan& plan = paper_plan();
  ASSERT_EQ(plan.status, PlanStatus::kSuccess);
  ASSERT_TRUE(plan.start_index);
  EXPECT_EQ(*plan.start_index, 0);  // task.start is nearest to configuration 1 at P1
  EXPECT_EQ(plan.path.sequence, std::vector<int>(11, 0));
  // Bild 12's QMIN column is configuration 1 of Bild 11 at every point.
  for (int k = 0; k < 11; ++k) {
    EXPECT_EQ(plan.graph.config(k, plan.path.sequence[static_cast<std::size_t>(k)]),
              plan.graph.config(k, 0));
  }
}

TEST(PaperExample, FreeStartPicksConfiguration2UnderTauButConfiguration1IsFaster) {
  // With a free start, MINPATH minimises over both start levels. Configuration 2
  // throughout is the shorter sequence under τ (Σ τ = 4.3786 s against 4.4924 s for
  // configuration 1 throughout): the paper's start level 1 is a constraint, not the
  // τ optimum. But τ is only a proxy for time: after SOTOS configuration 1 is the
  // faster (5.91 s against 7.12 s), and the timed selection plans it.
  Cell cell = testing::paper_cell();
  cell.start.reset();
  const Plan plan = plan_cell(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess);
  EXPECT_FALSE(plan.start_index);
  EXPECT_EQ(plan.minpath.sequence, std::vector<int>(11, 1));
  const Plan& fixed = paper_plan();
  EXPECT_NEAR(plan.minpath.cost, 4.3786, 5e-5);
  EXPECT_NEAR(fixed.minpath.cost, 4.4924, 5e-5);
  const EdgeMetric tau = make_edge_metric(Metric::kTime, cell.planner.velocity_limits,
                                          cell.planner.energy_coefficients);
  EXPECT_NEAR(plan.minpath.cost, path_cost(plan.graph, tau, std::vector<int>(11, 1)), 1e-12);
  EXPECT_NEAR(fixed.minpath.cost, path_cost(plan.graph, tau, std::vector<int>(11, 0)), 1e-12);
  // Timed selection: configuration 1 throughout, the fastest candidate.
  EXPECT_EQ(plan.path.sequence, std::vector<int>(11, 0));
  ASSERT_TRUE(plan.timing);
  for (const CandidateTiming& c : plan.candidates) {
    EXPECT_GE(c.duration, plan.timing->trajectory.duration() - 1e-12) << describe(c, false);
  }
  // Proxy selection keeps MINPATH's choice, and is slower.
  cell.planner.selection = Selection::kProxy;
  const Plan proxy = plan_cell(cell);
  EXPECT_EQ(proxy.path.sequence, std::vector<int>(11, 1));
  EXPECT_GT(proxy.timing->trajectory.duration(), plan.timing->trajectory.duration());
}

// The paper's 24.8 % "productivity gain from optimising over the configuration
// manifold alone" (section 5.7; Bild 13 with the process times is missing from our
// copy). Durations of configuration 1 and configuration 2 throughout under the
// readings of SOTOS (docs/paper_reproduction.md has the whole table):
//   stretch rule    check     checked   T1 [s]  T2 [s]  (T2-T1)/T1  (T2-T1)/T2
//   fixed α = 1.1   exact     quintic   5.9111  7.1162   20.39 %     16.93 %
//   fixed α = 1.1   exact     cubic     5.7272  7.0385   22.90 %     18.63 %
//   own ratio α_k   exact     quintic   5.5376  6.7963   22.73 %     18.52 %
//   own ratio α_k   exact     cubic     5.4492  6.7997   24.78 %     19.86 %
//   own ratio α_k   Z = 10    cubic     5.4464  6.7901   24.67 %     19.79 %
// 24.8 % appears when each violating interval is stretched by its own exceedance
// ratio (the paper's h_k := h_k·α_k), only the cubic is checked (as the paper does),
// and the gain is taken relative to the faster time.
struct Reading {
  TimingOptions::StretchRule rule;
  TimingOptions::Check check;
  bool check_quintic;
  double T1, T2;
};

TEST(PaperExample, ProductivityGainOf24_8PercentUnderThePaperReading) {
  Cell cell = testing::paper_cell();
  const Plan& plan = paper_plan();
  using R = TimingOptions::StretchRule;
  using C = TimingOptions::Check;
  const Reading readings[] = {{R::kFixed, C::kExact, true, 5.9111, 7.1162},
                              {R::kFixed, C::kExact, false, 5.7272, 7.0385},
                              {R::kExceedance, C::kExact, true, 5.5376, 6.7963},
                              {R::kExceedance, C::kExact, false, 5.4492, 6.7997},
                              {R::kExceedance, C::kSampled, false, 5.4464, 6.7901}};
  for (const Reading& r : readings) {
    cell.planner.timing.rule = r.rule;
    cell.planner.timing.check = r.check;
    cell.planner.timing.check_quintic = r.check_quintic;
    const double T1 = time_sequence(PlanningProblem(cell), plan.graph, std::vector<int>(11, 0)).duration;
    const double T2 = time_sequence(PlanningProblem(cell), plan.graph, std::vector<int>(11, 1)).duration;
    EXPECT_NEAR(T1, r.T1, 5e-5);
    EXPECT_NEAR(T2, r.T2, 5e-5);
  }
  // The paper's reading: 24.78 %, printed as 24.8 % (one decimal: ±0.05 %).
  cell.planner.timing.rule = R::kExceedance;
  cell.planner.timing.check = C::kExact;
  cell.planner.timing.check_quintic = false;
  const double T1 = time_sequence(PlanningProblem(cell), plan.graph, std::vector<int>(11, 0)).duration;
  const double T2 = time_sequence(PlanningProblem(cell), plan.graph, std::vector<int>(11, 1)).duration;
  EXPECT_NEAR(100 * (T2 - T1) / T1, 24.8, 0.05);
}

TEST(PaperExample, EnergyMetricAlsoKeepsOneArmConfiguration) {
  // Under ρ a change of arm configuration costs several radians in q2, q3 and q4 at
  // once; neither optimum switches.
  Cell cell = testing::paper_cell();
  cell.planner.metric = Metric::kEnergy;
  const Plan fixed = plan_cell(cell);
  EXPECT_EQ(fixed.path.sequence, std::vector<int>(11, 0));
  cell.start.reset();
  const Plan free = plan_cell(cell);
  ASSERT_TRUE(free.path.found);
  for (int j : free.path.sequence) EXPECT_EQ(j, free.path.sequence.front());
}

}  // namespace
}  // namespace cellplan
