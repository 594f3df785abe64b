// Loads a cell, plans it as the CLI does and prints the cycle time as a shortest
// round-trip decimal, for run.sh to compare with the installed CLI's plan.json.
#include <iostream>

#include "cellplan/cell_loader.h"
#include "cellplan/error.h"
#include "cellplan/json.h"
#include "cellplan/pipeline.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: cellplan_consumer CELL\n";
    return 2;
  }
  try {
    const cellplan::Cell cell = cellplan::load_cell(argv[1]);
    const cellplan::Plan plan = cellplan::plan_with_checks(cell);
    if (plan.status != cellplan::PlanStatus::kSuccess || !plan.timing) {
      std::cerr << "not planned: " << cellplan::to_string(plan.status) << "\n";
      return 1;
    }
    std::cout << cellplan::format_number(plan.timing->trajectory.duration()) << "\n";
    return 0;
  } catch (const cellplan::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
