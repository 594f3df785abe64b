#!/usr/bin/env python3
"""The stages plan_cell runs read the run, not the cell (issue 33): a PlanningProblem
holds the run's support points, start and options over the loaded cell, so a stretch or
a proposal is planned without copying the cell. A stage that read `cell.planner`,
`cell.support_points` or `cell.start` would silently plan with the cell's own values
instead of the run's (a stretch's selection, a deadline, a start). This fails on any
such read in the stage sources, comments and strings aside.

  scripts/stage_inputs.py [--self-test] [ROOT]
"""
import argparse
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from function_lengths import strip  # noqa: E402  (comments and strings blanked)

# The stages of plan_cell and the pick-and-place flow over it.
STAGES = [
    "src/core/planner.cpp", "src/core/elmo.cpp", "src/core/insertion.cpp", "src/core/candidates.cpp",
    "src/core/timing.cpp", "src/core/motion_check.cpp", "src/core/curve_deviation.cpp",
    "src/core/delivery_check.cpp", "src/core/plan_dynamics.cpp", "src/core/diagnosis.cpp",
    "src/core/feasible_graph.cpp", "src/pipeline/pick_and_place.cpp", "src/pipeline/pipeline.cpp",
]
READ = re.compile(r"\bcell_?\s*\.\s*(planner|support_points|start)\b")
# pipeline.cpp builds the run from the cell: reading the cell's own options there is its job.
ALLOWED = {("src/pipeline/pipeline.cpp", "planner")}


def reads(text):
    """(line, field) of every read of the cell's run fields in the text."""
    out = []
    for i, line in enumerate(strip(text).split("\n")):
        for m in READ.finditer(line):
            out.append((i + 1, m.group(1)))
    return out


def self_test():
    bad = "void f(const Cell& cell) {\n  int t = cell.planner.threads;\n  auto p = cell_.support_points;\n}\n"
    good = "// cell.planner is the cell's\nvoid f(const PlanningProblem& p) { auto s = \"cell.start\"; int t = p.planner.threads; }\n"
    assert reads(bad) == [(2, "planner"), (3, "support_points")], reads(bad)
    assert reads(good) == [], reads(good)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("root", nargs="?", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    ap.add_argument("--self-test", action="store_true")
    args = ap.parse_args()
    self_test()
    if args.self_test:
        return 0
    bad = []
    for rel in STAGES:
        path = os.path.join(args.root, rel)
        with open(path, encoding="utf-8") as f:
            for line, field in reads(f.read()):
                if (rel, field) not in ALLOWED:
                    bad.append("%s:%d: reads cell.%s; a stage reads the run's (PlanningProblem)" % (rel, line, field))
    for b in bad:
        print(b)
    print("%d stage files checked, %d reads of the cell's run fields" % (len(STAGES), len(bad)))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
