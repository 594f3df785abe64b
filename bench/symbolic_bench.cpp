// Symbolic derivation of the paper arm's kinematics and equations of motion (GiNaC).
#include <benchmark/benchmark.h>

#include "cellplan/cell_loader.h"
#include "cellplan/symbolic_model.h"

namespace {

void BM_SymbolicDerivationPaperArm(benchmark::State& state) {
  const cellplan::Cell cell = cellplan::load_cell(CELLPLAN_SOURCE_DIR "/cells/paper_pick_place.yaml");
  cellplan::SymbolicOptions options;
  options.symbols = state.range(0) != 0;
  for (auto _ : state) {
    const cellplan::SymbolicModel m = cellplan::symbolic_model(cell.robot, cell.group, options);
    benchmark::DoNotOptimize(m.metric.nops());
  }
}
BENCHMARK(BM_SymbolicDerivationPaperArm)->Arg(0)->Arg(1)->ArgName("symbols")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
