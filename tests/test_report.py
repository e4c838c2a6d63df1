"""``harv report``: a small paired campaign (healthy and a hard-over rudder at 1 s, unknown) on
3 s of the minimum-time Herbst, reported per condition with the issue's success bounds."""

import json
from pathlib import Path

from harness.cli import main
from harness.report import BETA_BOUND_DEG, HEADING_BOUND_DEG, success

REPO = Path(__file__).resolve().parent.parent


def test_success_needs_completion_and_both_bounds():
    ok = {"status": "completed", "metrics": {"heading_error_deg": -9.9, "max_abs_beta_deg": 2.9}}
    assert success(ok)[0]
    assert not success({**ok, "status": "departed", "reason": "beta"})[0]
    assert not success({**ok, "metrics": {"heading_error_deg": -HEADING_BOUND_DEG - 0.1,
                                          "max_abs_beta_deg": 1.0}})[0]
    assert not success({**ok, "metrics": {"heading_error_deg": 0.0, "max_abs_beta_deg": BETA_BOUND_DEG + 0.1}})[0]


def test_report_tables_a_paired_campaign(tmp_path):
    spec = tmp_path / "paired.toml"
    spec.write_text(f'''scenarios = ["{REPO / "runs" / "herbst" / "scenarios" / "min-time.toml"}"]
[sweep]
simulation.seed = [1]
simulation.duration_s = [3.0]
[[overrides]]
[[overrides]]
faults = [{{ at_s = 1.0, effector = "rudder", kind = "hardover" }}]
''')
    out = tmp_path / "batch"
    assert main(["batch", str(spec), "--out", str(out), "--jobs", "1"]) == 0
    assert main(["report", str(out)]) == 0
    text = (out / "report.md").read_text()
    assert "| min-time, healthy | 1 |" in text
    assert "| min-time, rudder hardover @1s unknown | 1 |" in text
    faulty = json.loads((out / "0002-min-time" / "meta.json").read_text())
    assert faulty["faults"][0]["properties"] == {"fcs/rudder-actuator/malfunction/fail_hardover": 1.0}
    healthy = json.loads((out / "0001-min-time" / "meta.json").read_text())
    assert healthy["faults"] == []


def test_report_of_a_folder_that_is_no_batch_is_one_line(tmp_path, capsys):
    assert main(["report", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "not a batch folder" in err


def test_report_of_a_batch_without_references_or_with_a_broken_or_missing_run(tmp_path, capsys):
    """Open-loop runs have no heading error to draw; a corrupt meta.json is one line; a run not
    yet flown is said in the report."""
    spec = tmp_path / "b.toml"
    spec.write_text(f'scenarios = ["{(REPO / "runs" / "demo-level.toml").as_posix()}"]\n'
                    '[sweep]\nsimulation.duration_s = [0.5, 1.0]\n')
    out = tmp_path / "out"
    assert main(["batch", str(spec), "--out", str(out)]) == 0
    assert main(["report", str(out)]) == 0
    assert "2 runs." in (out / "report.md").read_text()
    meta = out / "0002-demo-level" / "meta.json"
    good = meta.read_text()
    capsys.readouterr()
    for broken in ("{", "[]"):
        meta.write_text(broken)
        assert main(["report", str(out)]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and "0002-demo-level/meta.json: not a run's meta.json" in err, err
    meta.write_text(good)
    meta.unlink()
    assert main(["report", str(out)]) == 0
    assert "1 runs (1 planned runs not finished" in (out / "report.md").read_text()
