"""Shared fixtures of the Python module's tests. ctest sets PYTHONPATH to build/python and
CDPR_CLI to the cdpr executable they cross-check against."""
import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]
STANDIN = REPO / "robots" / "hephaestus_standin.yaml"
COGIRO = REPO / "robots" / "cogiro.yaml"
PAPER = REPO / "scenarios" / "paper_disturbance.yaml"


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("CDPR_CLI", str(REPO / "build" / "bin" / "cdpr"))
    if not os.path.exists(path):
        pytest.fail(f"the cdpr CLI is not at {path} (set CDPR_CLI)")
    return path


def run_cli(cli, *args):
    """(exit code, stdout, stderr) of the CLI."""
    done = subprocess.run([cli, *map(str, args)], capture_output=True, text=True, timeout=300)
    return done.returncode, done.stdout, done.stderr


def cli_json(cli, *args):
    code, out, err = run_cli(cli, *args)
    assert code == 0, err
    return json.loads(out)


def short_paper_scenario(tmp_path, hold=0.2, goal="[2.0, -0.8, 4.1, 0.0, 0.0, 0.0]"):
    """The paper scenario with a shorter path and hold (the same robot, gains and disturbance
    timing shifted into the run), written beside the repo's robots so the CLI can run it too."""
    text = PAPER.read_text()
    text = text.replace("robot: ../robots/", f"robot: {REPO / 'robots'}/")
    text = text.replace("goal:  [2.0,  0.0, 4.5, 0.0, 0.0, 0.0]", f"goal: {goal}")
    text = text.replace("hold: 1.0", f"hold: {hold}")
    text = text.replace("start: 2.0, duration: 0.1", "start: 0.5, duration: 0.1")
    path = tmp_path / "short_paper.yaml"
    path.write_text(text)
    return path
