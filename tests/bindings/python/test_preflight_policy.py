"""One pre-flight policy for every entry point (io::preflight_scenario): what `cdpr simulate`
refuses, cdpr.simulate refuses with the same line and a campaign records as `refused`; the
documented overrides (--force, preflight=False) run it anyway."""
import csv
import warnings

import pytest

import cdpr
from conftest import REPO, run_cli, short_paper_scenario

# Left of the stand-in's feasible workspace: no tensions within the limits hold the platform there.
INFEASIBLE_GOAL = "[0.5, 0.0, 4.5, 0.0, 0.0, 0.0]"
FEASIBLE_GOAL = [2.0, -0.8, 4.1, 0.0, 0.0, 0.0]


def test_simulate_refuses_what_the_cli_refuses_with_the_same_line(cli, tmp_path):
    path = short_paper_scenario(tmp_path, goal=INFEASIBLE_GOAL)
    code, _, err = run_cli(cli, "simulate", path, "--controller", "pid_plus", "--out",
                           tmp_path / "out", "--quiet")
    assert code == 2
    refusal = [line for line in err.splitlines() if not line.startswith("cdpr: warning:")]
    assert len(refusal) == 1 and "static wrench is infeasible" in refusal[0]
    scenario = cdpr.load_scenario(str(path))
    with pytest.raises(cdpr.InputError) as error:
        cdpr.simulate(scenario, "pid_plus")
    message = str(error.value)
    assert "\n" not in message
    # The CLI's line, but for the override each names.
    assert refusal[0] == "cdpr: " + message.replace("(preflight=False runs it anyway)",
                                                    "(--force runs it anyway)")
    decision = cdpr.preflight(scenario)
    assert decision["refused"] and decision["refusal"] in message


def test_preflight_false_runs_a_refused_task_with_a_warning(tmp_path):
    scenario = cdpr.load_scenario(str(short_paper_scenario(tmp_path, hold=0.0, goal=INFEASIBLE_GOAL)))
    scenario.duration = 0.2
    with pytest.warns(cdpr.PreflightWarning, match="running anyway"):
        run = cdpr.simulate(scenario, "pid_plus", preflight=False)
    assert run.metrics["samples"] > 0


def test_thin_margin_is_a_warning_not_a_refusal():
    # The NIST RoboCrane's circle leaves about 2.6 N of static tension slack: thin, runnable.
    path = REPO / "scenarios" / "nist_robocrane.yaml"
    scenario = cdpr.load_scenario(str(path))
    scenario.duration = 0.05
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        run = cdpr.simulate(scenario, "pid_plus")
    lines = [str(w.message) for w in caught if issubclass(w.category, cdpr.PreflightWarning)]
    assert lines == [f"{path}: pre-flight: " + cdpr.preflight(scenario)["summary"]]
    assert "thin static tension margin" in lines[0] and run.metrics["samples"] > 0


def write_campaign(tmp_path, scenario):
    path = tmp_path / "campaign.yaml"
    path.write_text(f"scenario: {scenario}\ncontrollers: [pid_plus]\nseed: 1\nsamples: 1\n"
                    f"vary:\n  trajectory.goal: {{values: [{FEASIBLE_GOAL}, {INFEASIBLE_GOAL}]}}\n"
                    "  trajectory.hold: {values: [0.0]}\n")
    return path


def campaign_rows(cli, campaign, out, *extra):
    code, _, err = run_cli(cli, "campaign", campaign, "--out", out, "--quiet", "--no-figures", *extra)
    assert code == 0, err
    with open(out / "runs.csv", newline="") as f:
        return {int(row["run"]): row for row in csv.DictReader(f)}


def test_a_campaign_records_a_refused_run_as_refused(cli, tmp_path):
    campaign = write_campaign(tmp_path, short_paper_scenario(tmp_path))
    rows = campaign_rows(cli, campaign, tmp_path / "out")
    assert rows[0]["status"] == "completed"
    assert rows[1]["status"] == "refused"
    assert rows[1]["message"].startswith("pre-flight: refused") and "static wrench is infeasible" in rows[1]["message"]
    assert rows[1]["max_translation_error"] == ""  # nothing was simulated
    # `--run 1` alone refuses it as `simulate` does: exit 2, the reason in row.csv.
    code, _, err = run_cli(cli, "campaign", campaign, "--out", tmp_path / "one", "--run", 1, "--quiet")
    assert code == 2 and "refused by the pre-flight check" in err
    assert "static wrench is infeasible" in (tmp_path / "one" / "row.csv").read_text()
    # --force runs it as the CLI's simulate --force would.
    forced = campaign_rows(cli, campaign, tmp_path / "forced", "--force")
    assert forced[1]["status"] != "refused" and forced[1]["max_translation_error"] != ""


ELASTIC = """
plant:
  cables: {stiffness: 2.0e6, damping: 0.0}
  winches: {drum_radius: 0.05, inertia: 0.01}
"""


def test_an_elastic_cable_that_starts_slack_is_refused(cli, tmp_path):
    # tension.min = 0 (as CASPR's force_min 0 imports): the min-norm static tensions put a cable at
    # 0 N, and an elastic cable at 0 N is slack from the first instant.
    robot = tmp_path / "robot.yaml"
    robot.write_text((REPO / "robots" / "hephaestus_standin.yaml").read_text()
                     .replace("tension: {min: 100.0, max: 14000.0}", "tension: {min: 0.0, max: 14000.0}"))
    path = short_paper_scenario(tmp_path)
    text = path.read_text().replace(f"robot: {REPO / 'robots'}/hephaestus_standin.yaml", f"robot: {robot}")
    path.write_text(text + ELASTIC)
    scenario = cdpr.load_scenario(str(path))
    tensions, _ = scenario.robot.static_tensions(scenario.start)
    assert tensions.min() == pytest.approx(0.0, abs=1e-6)  # the premise: a cable sits on τmin
    with pytest.raises(cdpr.InputError, match=r"starts slack.*tension.min"):
        cdpr.simulate(scenario, "pid_plus")
    code, _, err = run_cli(cli, "simulate", path, "--controller", "pid_plus", "--out", tmp_path / "o", "--quiet")
    assert code == 2 and "starts slack" in err
    # With tension.min > 0 the same plant is accepted.
    path.write_text(text.replace(f"robot: {robot}", f"robot: {REPO / 'robots'}/hephaestus_standin.yaml") + ELASTIC)
    assert not cdpr.preflight(cdpr.load_scenario(str(path)))["refused"]
