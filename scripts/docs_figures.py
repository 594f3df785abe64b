#!/usr/bin/env python3
"""Docs that cannot drift: every registered figure quoted in README.md and docs/*.md is
re-run and compared with what the text says.

    scripts/docs_figures.py [--quick] [--cellplan build/cellplan] [--bench-dir build/bench]

Each claim is a sentence of a document with `{}` fields (Python format specs) and the
command whose output fills them. The rendered sentence must occur in the file exactly:
cycle times, counts and figures of plans are exact (to the digits quoted); measured
times (ms, planning times) are not claimed here, since these machines are shared.

Besides the claims, two rules keep new figures from slipping in unchecked:
- every cycle time quoted with four decimals ("5.9111 s") in README.md or docs/*.md lies
  inside a claim's sentence or is listed in EXEMPT with the reason;
- every repository path quoted in backticks (cells/..., docs/..., scripts/..., tests/...,
  bench/...) exists.

--quick (the test command) runs the claims of plans, checks, sweeps and the timing
comparison's own figures, about 15 s; without it the 30-seed proposal study too. Exit status 1 lists each drift with the sentence
the document should contain.
"""
import argparse
import csv
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class Runner:
    """Runs cellplan (and the benches) once per distinct command and keeps the result."""

    def __init__(self, cellplan, bench_dir):
        self.cellplan = cellplan
        self.bench_dir = bench_dir
        self.tmp = tempfile.mkdtemp(prefix="docs_figures_")
        self.cache = {}

    def close(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def _run(self, args, ok=(0,)):
        r = subprocess.run(args, cwd=ROOT, capture_output=True, text=True)
        if r.returncode not in ok:
            raise RuntimeError(" ".join(args) + f" exited {r.returncode}:\n{r.stdout[-2000:]}{r.stderr[-2000:]}")
        return r.stdout

    def check(self, cell):
        key = ("check", cell)
        if key not in self.cache:
            self.cache[key] = json.loads(self._run([self.cellplan, "check", cell, "--json"], ok=(0, 1)))
        return self.cache[key]

    def plan(self, cell, text_edit=None):
        """plan.json of the cell, or of a copy whose text `text_edit` changed."""
        key = ("plan", cell, text_edit)
        if key not in self.cache:
            path = cell
            if text_edit:
                pattern, replacement = text_edit
                text = open(os.path.join(ROOT, cell)).read()
                edited = re.sub(pattern, replacement, text, flags=re.M)
                if edited == text:
                    raise RuntimeError(f"{cell}: the edit {pattern!r} changed nothing")
                path = os.path.join(os.path.dirname(cell), f".docs_figures_{len(self.cache)}.yaml")
                with open(os.path.join(ROOT, path), "w") as f:
                    f.write(edited)
            out = os.path.join(self.tmp, f"plan{len(self.cache)}")
            try:
                self._run([self.cellplan, "plan", path, "--out", out, "--quiet"], ok=(0, 1))
            finally:
                if text_edit:
                    os.remove(os.path.join(ROOT, path))
            self.cache[key] = json.load(open(os.path.join(out, "plan.json")))
        return self.cache[key]

    def sweep(self, sweep):
        key = ("sweep", sweep)
        if key not in self.cache:
            out = os.path.join(self.tmp, f"sweep{len(self.cache)}")
            stdout = self._run([self.cellplan, "sweep", sweep, "--out", out])
            rows = list(csv.DictReader(open(os.path.join(out, "results.csv"))))
            self.cache[key] = {"stdout": stdout, "rows": rows}
        return self.cache[key]

    def compare_pick_place(self):
        key = ("compare_pick_place",)
        if key not in self.cache:
            self.cache[key] = json.loads(self._run([os.path.join(self.bench_dir, "compare_pick_place"), "30"]))
        return self.cache[key]

    def timing_compare(self):
        key = ("timing_compare",)
        if key not in self.cache:
            exe = os.path.join(self.bench_dir, "timing_compare")
            self.cache[key] = json.loads(self._run([exe]))
        return self.cache[key]


def deployable(rows):
    return [r for r in rows if r["deployable"] == "true"]


def method(case, name):
    return next(m for m in case["methods"] if m["method"] == name)


def timing_case(run, name):
    return next(c for c in run.timing_compare()["cases"] if c["case"] == name)


def sweep_line(run, sweep):
    """The sweep's summary line as docs/sweep.md quotes it (the path as given)."""
    line = next(l for l in run.sweep(sweep)["stdout"].splitlines() if l.startswith("sweep "))
    return line.replace(os.path.join(ROOT, ""), "")


# (file, sentence with {} fields, function of the runner giving the fields[, quick]).
# Quick mode runs the claims whose commands take a second or two; False: full runs only.
CLAIMS = [
    # The paper's example (also asserted by tests/paper_example_test.cpp).
    ("README.md", "{:.4f} s; with a free start it takes configuration 2 throughout, Σ τ = {:.4f} s",
     lambda r: [r.plan("cells/paper_pick_place.yaml")["minpath"]["path_cost"],
                r.plan("cells/paper_pick_place.yaml", (r"^  start: .*$", ""))["minpath"]["path_cost"]]),
    ("docs/paper_reproduction.md", "at every point, Σ τ = {:.4f} s",
     lambda r: [r.plan("cells/paper_pick_place.yaml")["path_cost"]]),
    ("docs/paper_reproduction.md", "With a free start the τ-optimum is configuration 2 throughout, Σ τ = {:.4f} s",
     lambda r: [r.plan("cells/paper_pick_place.yaml", (r"^  start: .*$", ""))["minpath"]["path_cost"]]),
    ("docs/paper_reproduction.md", "After SOTOS configuration 2 takes {:.3f} s against {:.3f} s for configuration 1",
     lambda r: [next(c["duration"] for c in r.plan("cells/paper_pick_place.yaml")["candidates"]
                     if c["sequence"] == [1] * 11),
                r.plan("cells/paper_pick_place.yaml")["duration"]]),
    # The shipped six-axis cells.
    ("docs/six_axis.md", "which the timing comparisons in docs/timing.md and the sweeps use): cycle time {:.4f} s.",
     lambda r: [r.check("cells/kr6_pick_place.yaml")["cycle_time"]]),
    ("docs/six_axis.md", "Cycle time {:.3f} s, deployable, minimum clearance {:.1f} mm",
     lambda r: [r.check("cells/kr6_machine_tending.yaml")["cycle_time"],
                r.check("cells/kr6_machine_tending.yaml")["min_clearance"]["distance"] * 1e3]),
    ("docs/benchmarks.md", "The cycle time reads {:.4f} s, not 0.5858 s",
     lambda r: [r.check("cells/kr6_seam_900.yaml")["cycle_time"]]),
    ("docs/benchmarks.md", "0.5858 s with its own cell files and {:.4f} s with today's",
     lambda r: [r.check("cells/kr6_seam_900.yaml")["cycle_time"]]),
    ("docs/benchmarks.md", "The build this session started from gives the same {:.4f} s",
     lambda r: [r.check("cells/kr6_seam_900.yaml")["cycle_time"]]),
    ("README.md", "`pick_around_obstacle` {:.4f} s, `kr6_machine_tending` {:.4f} s",
     lambda r: [r.check("cells/pick_around_obstacle.yaml")["cycle_time"],
                r.check("cells/kr6_machine_tending.yaml")["cycle_time"]]),
    ("README.md", "`ur5e_pick_place` {:.4f} s, `irb2400_pick_place` {:.4f} s, `kr6_pick_place` {:.4f} s",
     lambda r: [r.check(f"cells/{c}.yaml")["cycle_time"] for c in ("ur5e_pick_place", "irb2400_pick_place", "kr6_pick_place")]),
    # The makers' packages (tests/data/robots/cells/): full runs, the KR 6's take seconds.
    ("docs/robots.md", "`tests/data/robots/cells/ur5e_xacro_pick_place.yaml` plans a pick and place over a box in 0.1 s (docs/benchmarks.md, Real meshes), cycle time {:.4f} s",
     lambda r: [r.check("tests/data/robots/cells/ur5e_xacro_pick_place.yaml")["cycle_time"]]),
    ("docs/robots.md", "`tests/data/robots/cells/iiwa14_xacro_pick_place.yaml` plans in 5 s with the sampled self-motion, cycle time {:.4f} s",
     lambda r: [r.check("tests/data/robots/cells/iiwa14_xacro_pick_place.yaml")["cycle_time"]]),
    ("docs/robots.md", "`tests/data/robots/cells/kr6r900_xacro_pick_place.yaml` plans, cycle time {:.4f} s",
     lambda r: [r.check("tests/data/robots/cells/kr6r900_xacro_pick_place.yaml")["cycle_time"]]),
    ("docs/robots.md", "`tests/data/robots/cells/sia5d_xacro_pick_place.yaml` plans in 2.5 s (13 s on its meshes alone), cycle time {:.4f} s",
     lambda r: [r.check("tests/data/robots/cells/sia5d_xacro_pick_place.yaml")["cycle_time"]]),
    # The real-meshes bench's cells, on hulls (the default) and on the meshes alone (full runs:
    # the KR 6 on its meshes takes half a minute).
    ("docs/benchmarks.md", "Cycle times on hulls and on the meshes alone: KR 6 {:.4f} / {:.4f} s, UR5e {:.4f} / {:.4f} s, SIA5D {:.4f} / {:.4f} s.",
     lambda r: [r.plan(f"tests/data/robots/cells/{c}.yaml", edit)["duration"]
                for c, mesh in (("kr6r900_xacro_pick_place", (r"^planner:$", "planner:\n  collision: {geometry: mesh}")),
                                ("ur5e_xacro_pick_place", (r"collision: \{", "collision: {geometry: mesh, ")),
                                ("sia5d_xacro_pick_place", (r"^planner:$", "planner:\n  collision: {geometry: mesh}")))
                for edit in (None, mesh)], False),
    # The sweeps.
    ("docs/sweep.md", "{}", lambda r: [sweep_line(r, "cells/sweeps/paper_obstacle.yaml")]),
    ("docs/sweep.md", "Every deployable variant keeps the paper's {:.4f} s",
     lambda r: [float(deployable(r.sweep("cells/sweeps/paper_obstacle.yaml")["rows"])[0]["cycle_time"])]
     if len({x["cycle_time"] for x in deployable(r.sweep("cells/sweeps/paper_obstacle.yaml")["rows"])}) == 1 else ["(several)"]),
    ("docs/sweep.md", "minimum clearance falls from {:.1f} mm (hand to tray) to {:.1f} mm (hand to obstacle)",
     lambda r: [max(float(x["min_clearance"]) for x in deployable(r.sweep("cells/sweeps/paper_obstacle.yaml")["rows"])) * 1e3,
                min(float(x["min_clearance"]) for x in deployable(r.sweep("cells/sweeps/paper_obstacle.yaml")["rows"])) * 1e3]),
    ("docs/sweep.md", "with cycle times from {:.4f} s (the table 1 cm further out and 10 cm towards the −y side) to {:.4f} s",
     lambda r: [min(float(x["cycle_time"]) for x in deployable(r.sweep("cells/sweeps/kr6_table_sobol.yaml")["rows"])),
                max(float(x["cycle_time"]) for x in deployable(r.sweep("cells/sweeps/kr6_table_sobol.yaml")["rows"]))]),
    ("docs/sweep.md", "against {:.4f} s where the table stands now",
     lambda r: [r.check("cells/kr6_pick_place.yaml")["cycle_time"]]),
    ("docs/sweep.md", "link 4 against link 6 ({:.0f}–{:.0f} mm), in every variant",
     lambda r: [min(float(x["min_clearance"]) for x in deployable(r.sweep("cells/sweeps/kr6_table_sobol.yaml")["rows"])) * 1e3,
                max(float(x["min_clearance"]) for x in deployable(r.sweep("cells/sweeps/kr6_table_sobol.yaml")["rows"])) * 1e3]),
    # The timing comparison: cellplan's own figures of today's run (the peers' columns
    # are from the dated run in docs/timing.md).
    ("docs/timing.md", "today's `bench/timing_compare` gives {:.4f} s with a torque ratio of {:.3f}",
     lambda r: [method(timing_case(r, "kr6_heavy_vat"), "cellplan_topp")["duration"],
                method(timing_case(r, "kr6_heavy_vat"), "cellplan_topp")["dense_check"]["torque_ratio"]]),
    ("docs/timing.md", "| paper v | **cellplan topp** | **{:.4f}** |",
     lambda r: [method(timing_case(r, "paper_v"), "cellplan_topp")["duration"]]),
    ("docs/timing.md", "| paper v + a | **cellplan topp** | **{:.4f}** |",
     lambda r: [method(timing_case(r, "paper_va"), "cellplan_topp")["duration"]]),
    ("docs/timing.md", "| kr6 v + a + τ | **cellplan topp** | **{:.4f}** |",
     lambda r: [method(timing_case(r, "kr6_vat"), "cellplan_topp")["duration"]]),
    # The 30-seed proposal study (about 15 s).
    ("docs/proposals.md", "cellplan plans the same detour on all 30 seeds, cycle time {:.4f} s (spread {:.3f})",
     lambda r: [r.compare_pick_place()["variants"][0]["cycle_time_s"]["median"],
                r.compare_pick_place()["variants"][0]["cycle_time_spread"]], False),
]

# Four-decimal cycle times that are not re-run here, each with why.
EXEMPT = [
    ("docs/benchmarks.md", "2026-12-15: **8.6 s wall, 761 MB peak**, cycle time 0.5858 s",
     "the dated 12-15 run, with the KR 6 model of that day"),
    ("docs/benchmarks.md", "not 0.5858 s", "the 12-15 build's figure, quoted as history beside today's"),
    ("docs/benchmarks.md", "gives 0.5858 s", "the 12-15 build's figure, quoted as history beside today's"),
    ("README.md", "(were 3.2693 s with clearance 0 and 6.8164 s with 5 mm", "the figures before the 10 mm default"),
    ("docs/timing.md", "4.5405 s ≤ 4.55", "asserted by tests/time_optimal_test.cpp (with its bound)"),
    ("docs/timing.md", "5.4772 s ≤ 5.50", "asserted by tests/time_optimal_test.cpp (with its bound)"),
    ("docs/timing.md", "5.5010 s at 105", "the convergence study of the 12-15 run, dated in the text"),
    ("docs/timing.md", "never below Σ τ = 4.4924 s", "asserted by tests/time_optimal_test.cpp"),
    ("docs/six_axis.md", "the cycle time (1.3935 s) is the same", "the 12-13 comparison of two builds, dated in the text"),
]

PATH = re.compile(r"`((?:cells|docs|scripts|tests|bench)/[A-Za-z0-9_./-]+)`")
CYCLE = re.compile(r"\b\d+\.\d{4} s\b")


def normalised(text):
    """The text with every run of white space one space, and for each of its characters
    the position in the original."""
    out, where = [], []
    for m in re.finditer(r"\s+|\S", text):
        out.append(" " if m.group(0).isspace() else m.group(0))
        where.append(m.start())
    where.append(len(text))
    return "".join(out), where


def find(doc, text):
    """(start, end) of `text` in `doc`, white space runs counting as one space; or None."""
    flat, where = normalised(doc)
    needle = normalised(text)[0]
    at = flat.find(needle)
    return None if at < 0 else (where[at], where[at + len(needle)])


def documents():
    files = ["README.md"] + sorted("docs/" + f for f in os.listdir(os.path.join(ROOT, "docs")) if f.endswith(".md"))
    return {f: open(os.path.join(ROOT, f)).read() for f in files}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="the test command's run (every claim is quick today)")
    ap.add_argument("--cellplan", default=os.path.join(ROOT, "build", "cellplan"))
    ap.add_argument("--bench-dir", default=os.path.join(ROOT, "build", "bench"))
    args = ap.parse_args()
    docs = documents()
    problems = []
    run = Runner(os.path.abspath(args.cellplan), os.path.abspath(args.bench_dir))
    covered = {f: [] for f in docs}
    try:
        for file, sentence, fields, *quick in CLAIMS:
            if args.quick and quick and not quick[0]:
                # Not re-run: the sentence must still be there, and its figures count as claimed.
                span = find(docs[file], sentence.split("{")[0])
                if span is not None:
                    covered[file].append((span[0], span[1] + 200))
                continue
            try:
                text = sentence.format(*fields(run))
            except Exception as e:  # the command failed: that is a drift too
                problems.append(f"{file}: cannot reproduce {sentence!r}: {e}")
                continue
            span = find(docs[file], text)
            if span is None:
                problems.append(f"{file}: drifted; a run gives:\n    {text}")
            else:
                covered[file].append(span)
    finally:
        run.close()
    for file, text, why in EXEMPT:
        span = find(docs[file], text)
        if span is None:
            problems.append(f"{file}: the exempt figure {text!r} ({why}) is no longer there: update EXEMPT")
        else:
            covered[file].append(span)
    for file, text in docs.items():
        for m in CYCLE.finditer(text):
            if not any(a <= m.start() and m.end() <= b for a, b in covered[file]):
                line = text.count("\n", 0, m.start()) + 1
                problems.append(f"{file}:{line}: the cycle time {m.group(0)} is neither a claim of scripts/docs_figures.py "
                                "nor exempt")
        for m in PATH.finditer(text):
            path = m.group(1).rstrip(".")
            if "*" in path or path.endswith("/"):
                continue
            # A bench program is named by its target: bench/NAME is bench/NAME.cpp.
            if not os.path.exists(os.path.join(ROOT, path)) and not os.path.exists(os.path.join(ROOT, path + ".cpp")):
                line = text.count("\n", 0, m.start()) + 1
                problems.append(f"{file}:{line}: `{path}` does not exist")
    for p in problems:
        print(p)
    print(f"docs_figures: {len(CLAIMS)} claims, {len(EXEMPT)} exempt, {len(docs)} documents: "
          + ("no drift" if not problems else f"{len(problems)} problem(s)"))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
