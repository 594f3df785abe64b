#!/usr/bin/env python3
"""The shipped cells' plans, byte for byte: a refactoring must not change them.

    scripts/golden_plans.py [--update] [--cellplan build/cellplan]

Plans every cells/*.yaml and compares each plan.json (without its measured times, the
only members that differ between two runs) with the SHA-256 stored in
tests/data/golden_plans.json, and its cycle time (so that a difference says how much).
--update rewrites the file: for a change meant to alter plans, whose diff then shows
which cells changed. Exit status 1 names every cell that differs.
"""
import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STORE = os.path.join(ROOT, "tests", "data", "golden_plans.json")


def without_times(x):
    """The document without its measured times: `timings_ms`, a stretch's `planning_ms`
    (every member named *_ms), the only members that differ between two runs."""
    if isinstance(x, dict):
        return {k: without_times(v) for k, v in x.items() if not k.endswith("_ms")}
    if isinstance(x, list):
        return [without_times(v) for v in x]
    return x


def fingerprint(cellplan, cell, tmp):
    out = os.path.join(tmp, os.path.basename(cell))
    r = subprocess.run([cellplan, "plan", cell, "--out", out, "--quiet"], cwd=ROOT, capture_output=True, text=True)
    if r.returncode not in (0, 1):
        raise RuntimeError(f"{cell}: cellplan plan exited {r.returncode}: {r.stderr.strip()}")
    text = open(os.path.join(out, "plan.json")).read()
    plan = without_times(json.loads(text))
    # Python writes each double as its shortest round trip, as cellplan does: the same
    # plan gives the same bytes.
    canonical = json.dumps(plan, ensure_ascii=False, separators=(",", ":"))
    return {"sha256": hashlib.sha256(canonical.encode()).hexdigest(), "status": plan["status"],
            "duration": plan.get("duration")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--update", action="store_true", help="store the plans of this build")
    ap.add_argument("--cellplan", default=os.path.join(ROOT, "build", "cellplan"))
    args = ap.parse_args()
    cells = sorted("cells/" + f for f in os.listdir(os.path.join(ROOT, "cells")) if f.endswith(".yaml"))
    with tempfile.TemporaryDirectory(prefix="golden_plans_") as tmp:
        now = {c: fingerprint(os.path.abspath(args.cellplan), c, tmp) for c in cells}
    if args.update:
        with open(STORE + ".tmp", "w") as f:
            json.dump(now, f, indent=2, sort_keys=True)
            f.write("\n")
        os.replace(STORE + ".tmp", STORE)
        print(f"golden_plans: stored {len(now)} plans in {os.path.relpath(STORE, ROOT)}")
        return 0
    stored = json.load(open(STORE))
    problems = []
    for c in sorted(set(stored) | set(now)):
        if c not in now:
            problems.append(f"{c}: stored, but there is no such cell any more")
        elif c not in stored:
            problems.append(f"{c}: a cell without a stored plan (scripts/golden_plans.py --update)")
        elif stored[c] != now[c]:
            s, n = stored[c], now[c]
            problems.append(f"{c}: the plan changed (status {s['status']} -> {n['status']}, cycle time "
                            f"{s['duration']} -> {n['duration']} s)")
    for p in problems:
        print(p)
    print(f"golden_plans: {len(now)} cells, " + ("every plan as stored" if not problems else
                                                 f"{len(problems)} differ; if meant, scripts/golden_plans.py --update"))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
