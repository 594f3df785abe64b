"""The Python module against the CLI on the same cells: the same plan, bit for bit."""
import json
import os
import subprocess
import tempfile

import numpy as np
import pytest

import cellplan

SOURCE = os.environ["CELLPLAN_SOURCE_DIR"]
BINARY = os.environ["CELLPLAN_BINARY"]
PAPER = os.path.join(SOURCE, "cells", "paper_pick_place.yaml")


def cli_plan(cell, out):
    subprocess.run([BINARY, "plan", cell, "--out", out, "--quiet"], check=True)
    with open(os.path.join(out, "plan.json")) as f:
        return json.load(f)


def test_load_cell():
    cell = cellplan.load_cell(PAPER)
    assert cell.name == "paper-pick-place"
    assert cell.dof == 4
    assert cell.support_points == 11
    assert len(cell.joint_names) == 4


def test_plan_is_the_cli_plan_bit_for_bit():
    cell = cellplan.load_cell(PAPER)
    result = cellplan.plan(cell)
    assert result.status == "success"
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "out")
        reference = cli_plan(PAPER, out)
        assert result.duration == reference["duration"]
        assert result.sequence == reference["sequence"]
        csv = np.genfromtxt(os.path.join(out, "trajectory.csv"), delimiter=",", skip_header=1)
        with open(os.path.join(out, "trajectory.csv")) as f:
            header = f.readline().strip().split(",")
    assert result.trajectory_columns == header
    traj = result.trajectory
    assert traj.shape == csv.shape
    assert traj.shape[1] == 1 + 5 * cell.dof
    # Shortest round-trip decimals in the CSV: the same doubles.
    np.testing.assert_array_equal(traj, csv)
    assert traj[0, 0] == 0.0
    assert traj[-1, 0] == pytest.approx(result.duration, abs=1e-12)
    assert result.json()["duration"] == result.duration


def test_check_is_the_cli_verdict():
    verdict = cellplan.check(cellplan.load_cell(PAPER))
    assert verdict["deployable"] is True
    cli = subprocess.run([BINARY, "check", PAPER, "--json"], capture_output=True, text=True, check=True)
    reference = json.loads(cli.stdout)
    assert verdict["cycle_time"] == reference["cycle_time"]
    assert verdict["reasons"] == reference["reasons"]


def test_bad_input_raises_with_file_line_and_field():
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "cell.yaml")
        with open(PAPER) as f:
            text = f.read()
        text = text.replace("robot:\n", "robot:\n  colour: red\n", 1)
        text = text.replace("robots/paper_arm.urdf", os.path.join(SOURCE, "cells", "robots", "paper_arm.urdf"))
        text = text.replace("../meshes/", os.path.join(SOURCE, "meshes") + "/")
        with open(path, "w") as f:
            f.write(text)
        with pytest.raises(cellplan.InputError) as e:
            cellplan.load_cell(path)
    message = str(e.value)
    assert message.startswith(path + ":")
    assert "robot.colour: unknown key" in message
    assert isinstance(e.value, ValueError)
    with pytest.raises(cellplan.InputError, match="cell file"):
        cellplan.load_cell(os.path.join(SOURCE, "cells", "no_such_cell.yaml"))


def test_an_unreachable_point_is_a_status_not_an_exception():
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "far.yaml")
        with open(PAPER) as f:
            text = f.read()
        text = text.replace("{r: 0.40,  zeta: 0.55", "{r: 0.99,  zeta: 0.55", 1)  # P11 beyond reach
        text = text.replace("robots/paper_arm.urdf", os.path.join(SOURCE, "cells", "robots", "paper_arm.urdf"))
        text = text.replace("../meshes/", os.path.join(SOURCE, "meshes") + "/")
        with open(path, "w") as f:
            f.write(text)
        result = cellplan.plan(cellplan.load_cell(path))
    assert result.status == "unreachable"
    assert result.duration is None
    assert any("P11" in d for d in result.diagnosis)
    assert result.trajectory is None  # as the CLI withholds trajectory.csv


def test_the_seed_argument_is_the_cli_seed():
    cell = cellplan.load_cell(os.path.join(SOURCE, "cells", "pick_around_obstacle.yaml"))
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([BINARY, "plan", cell.file, "--out", os.path.join(d, "o"), "--seed", "5", "--quiet"], check=True)
        with open(os.path.join(d, "o", "plan.json")) as f:
            reference = json.load(f)
    assert cellplan.plan(cell, seed=5).duration == reference["duration"]
    assert cell.seed == 1  # the loaded cell is not changed


def test_the_metric_argument_is_the_cli_metric():
    """plan(cell, metric=) overrides planner.metric as --metric does (one PlanOverrides)."""
    cell = cellplan.load_cell(PAPER)
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([BINARY, "plan", cell.file, "--out", os.path.join(d, "o"), "--metric", "energy", "--quiet"], check=True)
        with open(os.path.join(d, "o", "plan.json")) as f:
            reference = json.load(f)
    assert reference["metric"] == "energy"
    result = cellplan.plan(cell, metric="energy")
    assert result.duration == reference["duration"]
    with pytest.raises(cellplan.InputError, match="metric"):
        cellplan.plan(cell, metric="speed")


def test_bad_arguments_raise_type_and_value_errors_not_a_crash():
    """SecurityTest's Python side: None, other types and NUL bytes are refused with a
    message; os.PathLike is a path; a failed plan hands out no trajectory."""
    import pathlib

    for call in (lambda: cellplan.plan(None), lambda: cellplan.check(None), lambda: cellplan.plan(None, seed=1)):
        with pytest.raises(TypeError, match="cell must be a cellplan.Cell"):
            call()
    for bad in (None, 42, b"cells/paper_pick_place.yaml", ["x"]):
        with pytest.raises(TypeError, match="path must be str or os.PathLike"):
            cellplan.load_cell(bad)
    with pytest.raises(ValueError, match="a path cannot hold a NUL character"):
        cellplan.load_cell(PAPER + "\0.evil")
    with pytest.raises(cellplan.InputError, match="a path cannot hold a NUL character"):
        cellplan.load_cell("x\0y")
    with pytest.raises(TypeError):
        cellplan.plan(cellplan.load_cell(PAPER), seed="5")
    cell = cellplan.load_cell(pathlib.Path(PAPER))
    assert cell.name == "paper-pick-place"
    with tempfile.TemporaryDirectory() as d:
        missing = pathlib.Path(d) / "none.yaml"
        with pytest.raises(cellplan.InputError, match="none.yaml"):
            cellplan.load_cell(missing)
