"""Reference table reader and the `harv optimise` command line (bad input, solver failure)."""

import dataclasses
import json
import math

import numpy as np
import pandas as pd
import pytest

from aircraft.errors import InputError
from harness.cli import main
from trajectory.herbst_problems import HerbstConfig
from trajectory.reference import COLUMNS, read_reference, write_reference


def _table(n=5):
    t = np.linspace(0.0, 2.0, n)
    data = {c: np.zeros(n) for c in COLUMNS}
    data.update(time_s=t, alpha_deg=10.0 * t, mu_deg=-20.0 * t, v_mps=100.0 - t, stage=np.ones(n))
    return pd.DataFrame(data)[list(COLUMNS)]


def test_reader_interpolates_linearly_and_holds_the_ends(tmp_path):
    path = tmp_path / "ref.csv"
    write_reference(path, _table(), {"problem": "test"})
    ref = read_reference(path)
    assert ref.duration_s == pytest.approx(2.0)
    alpha, beta, mu = ref.at(0.75)
    assert alpha == pytest.approx(math.radians(7.5)) and mu == pytest.approx(math.radians(-15.0))
    assert beta == 0.0
    assert ref.at(-1.0)[0] == pytest.approx(0.0)
    assert ref.at(99.0)[0] == pytest.approx(math.radians(20.0))
    assert json.loads(path.with_suffix(".json").read_text())["problem"] == "test"


def test_reader_names_the_missing_columns(tmp_path):
    path = tmp_path / "bad.csv"
    _table().drop(columns=["mu_deg", "nz_g"]).to_csv(path, index=False)
    with pytest.raises(InputError, match=r"bad\.csv: missing columns mu_deg, nz_g"):
        read_reference(path)


def test_reader_rejects_non_numbers_and_unordered_time(tmp_path):
    table = _table().astype({"alpha_deg": object})
    table.loc[2, "alpha_deg"] = "abc"
    path = tmp_path / "nan.csv"
    table.to_csv(path, index=False)
    with pytest.raises(InputError, match="line 4, column alpha_deg"):
        read_reference(path)
    table = _table()
    table.loc[3, "time_s"] = 0.1
    table.to_csv(path, index=False)
    with pytest.raises(InputError, match="time_s: times must increase"):
        read_reference(path)


@pytest.mark.parametrize(("column", "value", "expected"), [
    ("v_mps", -0.5, "line 5, column v_mps: -0.5 is not a speed \\(>= 0\\)"),
    ("v_mps", -50.0, "line 5, column v_mps: -50 is not a speed \\(>= 0\\)"),
    ("throttle", 1.5, "line 5, column throttle: 1.5 is not in \\[0, 1\\]"),
    ("throttle", -0.2, "line 5, column throttle: -0.2 is not in \\[0, 1\\]")])
def test_reader_rejects_a_speed_or_a_throttle_a_controller_cannot_take(tmp_path, column, value, expected):
    table = _table()
    if column == "throttle":
        table["throttle"] = 1.0
    table.loc[3, column] = value
    path = tmp_path / "bad.csv"
    table.to_csv(path, index=False)
    with pytest.raises(InputError, match=r"bad\.csv: " + expected):
        read_reference(path)
    table.loc[3, column] = 0.5 if column == "throttle" else 30.0
    table.to_csv(path, index=False)
    read_reference(path)        # inside: read


def test_reader_reports_a_missing_file(tmp_path):
    with pytest.raises(InputError, match="not found"):
        read_reference(tmp_path / "none.csv")


@pytest.mark.parametrize("argv", [
    ["--problem", "cobra"],
    ["--method", "simplex"],
    ["--alpha-max-deg", "120"],
    ["--intervals", "1"],
    ["--problem", "min-time", "--trim-constraint", "off"],       # its trim forces need it
    ["--method", "steepest-descent", "--no-vector-force"],        # the paper's formulation only
    ["--method", "steepest-descent", "--trim-constraint", "on"],  # it would only report it
])
def test_cli_bad_input_exits_2_and_writes_nothing(tmp_path, capsys, argv):
    out = tmp_path / "ref.csv"
    assert main(["optimise", "herbst", "--out", str(out), *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("harv: error:")
    assert not out.exists() and not out.with_suffix(".json").exists()


# every option whose value HerbstConfig.validate checks, a bad value, and the option the line names
BAD_OPTIONS = [
    (["--alpha-min-deg", "-20"], "--alpha-min-deg = -20.0"),
    (["--alpha-max-deg", "95"], "--alpha-max-deg = 95.0"),
    (["--problem", "min-time", "--alpha-min-deg", "80"], "--alpha-min-deg/--alpha-max-deg = (80.0, 70.0)"),
    (["--nz-max-g", "0.5"], "--nz-max-g = 0.5"),
    (["--gamma-max-deg", "89"], "--gamma-max-deg = 89.0"),
    (["--gamma-max-deg", "50"], "--gamma-max-deg = 50.0: not above the stage-1 target"),
    (["--h0-m", "20000"], "--h0-m = 20000.0"),
    (["--v0-mps", "-1"], "--v0-mps = -1.0"),
    (["--final-speed-mps", "0"], "--final-speed-mps = 0.0"),
    (["--min-end-speed-mps", "300"], "--min-end-speed-mps = 300.0"),
    (["--intervals", "1"], "--intervals = 1"),
    (["--mesh-refinements", "9"], "--mesh-refinements = 9"),
    (["--max-iter", "0"], "--max-iter = 0"),
    (["--stage1-target", "-1", "60"], "--stage1-target = (-1.0, 60.0)"),
    (["--moment-feasibility", "--moment-margin", "0.7"], "--moment-margin = 0.7"),
    (["--moment-feasibility", "--vector-force"], "--moment-feasibility needs thrust along body x (--vector-force"),
    (["--moment-feasibility", "--no-trim-forces"], "--moment-feasibility needs the stabilator's trim forces "
                                                   "(--trim-forces)"),
    (["--moment-feasibility", "--trim-constraint", "off"], "--moment-feasibility needs the pitch-trim constraint "
                                                           "(--trim-constraint)"),
    (["--trim-forces", "--trim-constraint", "off"], "--trim-forces needs the pitch-trim constraint (--trim-constraint)"),
    (["--problem", "cobra"], "--problem 'cobra' unknown"),
]
FIELDS = [f.name for f in dataclasses.fields(HerbstConfig) if "_" in f.name]   # not words of the line


@pytest.mark.parametrize("argv", [["--vector-force"], ["--no-trim-forces"], ["--trim-constraint", "off"]])
def test_a_min_time_flag_that_needs_the_formulation_without_moment_feasibility_says_how(tmp_path, capsys, argv):
    """Moment feasibility is the min-time problem's default, so the user may not have asked for it:
    the line says how to turn it off; for the paper problem, where it was asked for, it does not."""
    hint = "; it is the min-time problem's default, --no-moment-feasibility without it\n"
    assert main(["optimise", "herbst", "--problem", "min-time", "--out", str(tmp_path / "ref.csv"), *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.endswith(hint), err
    assert main(["optimise", "herbst", "--moment-feasibility", "--out", str(tmp_path / "ref.csv"), *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "needs" in err and "default" not in err, err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("argv, option", BAD_OPTIONS, ids=[" ".join(a) for a, _ in BAD_OPTIONS])
def test_cli_bad_input_names_the_option_not_the_field(tmp_path, capsys, argv, option):
    assert main(["optimise", "herbst", "--out", str(tmp_path / "ref.csv"), *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"harv: error: harv optimise herbst: {option}"), err
    assert not [name for name in FIELDS if name in err], err


SD_ONLY = "an option of --method steepest-descent; --method collocation does not use it"
COLLOCATION_ONLY = "an option of --method collocation; --method steepest-descent does not use it"


@pytest.mark.parametrize("argv, line", [
    (["--method", "steepest-descent", "--hessian", "exact"], f"--hessian: {COLLOCATION_ONLY}"),
    (["--method", "steepest-descent", "--intervals", "20"], f"--intervals: {COLLOCATION_ONLY}"),
    (["--method", "steepest-descent", "--mesh-refinements", "0"], f"--mesh-refinements: {COLLOCATION_ONLY}"),
    (["--method", "steepest-descent", "--gamma-max-deg", "61"], f"--gamma-max-deg: {COLLOCATION_ONLY}"),
    (["--sd-intervals", "50"], f"--sd-intervals: {SD_ONLY}"),          # with the (default) collocation
])
def test_cli_refuses_an_option_the_method_does_not_use(tmp_path, capsys, argv, line):
    out = tmp_path / "ref.csv"
    assert main(["optimise", "herbst", "--out", str(out), *argv]) == 2
    err = capsys.readouterr().err
    assert err == f"harv: error: harv optimise herbst: {line}\n" and not out.exists(), err


def test_cli_solver_failure_exits_1_with_ipopt_status_and_no_file(tmp_path, capsys):
    out = tmp_path / "ref.csv"
    assert main(["optimise", "herbst", "--max-iter", "3", "--intervals", "6",
                 "--out", str(out)]) == 1
    assert "Maximum_Iterations_Exceeded" in capsys.readouterr().err
    assert not out.exists() and not out.with_suffix(".json").exists()
    assert list(tmp_path.iterdir()) == []


def test_cli_writes_a_readable_reference_with_its_record(tmp_path):
    out = tmp_path / "min-time.csv"
    assert main(["optimise", "herbst", "--problem", "min-time", "--intervals", "16",
                 "--out", str(out)]) == 0
    ref = read_reference(out)
    meta = json.loads(out.with_suffix(".json").read_text())
    assert meta["problem"] == "min-time" and meta["method"] == "collocation"
    assert meta["solver"]["status"] == "Solve_Succeeded"
    assert ref.duration_s == pytest.approx(meta["cost"]["final_time_s"])
    assert any(p.endswith("f18harv.xml") for p in meta["model_files"])
    assert [c for c in pd.read_csv(out).columns] == list(COLUMNS)


def test_cli_formulation_flags_reach_the_problem_and_its_record(tmp_path):
    # the min-time problem in the paper's formulation: the optimiser turns the thrust
    out = tmp_path / "min-time-vectored.csv"
    assert main(["optimise", "herbst", "--problem", "min-time", "--intervals", "16", "--no-moment-feasibility",
                 "--vector-force", "--no-trim-forces", "--out", str(out)]) == 0
    meta = json.loads(out.with_suffix(".json").read_text())
    assert meta["config"]["vector_force"] is True
    assert meta["config"]["stabilator_trim_forces"] is False
    assert meta["constraint_violations"]["pitch_trim"]["stabilator_trim_forces"] is False
    assert pd.read_csv(out)["tv_pitch_deg"].abs().max() > 5.0


def test_cli_steepest_descent_refuses_the_min_time_problem(tmp_path, capsys):
    out = tmp_path / "ref.csv"
    assert main(["optimise", "herbst", "--method", "steepest-descent", "--problem", "min-time",
                 "--out", str(out)]) == 2
    assert "paper only" in capsys.readouterr().err
    assert not out.exists()


def test_mu_crossing_180_deg_is_interpolated_the_short_way(tmp_path):
    table = pd.DataFrame({name: np.zeros(2) for name in COLUMNS})
    table["time_s"] = [0.0, 1.0]
    table["mu_deg"] = [170.0, -170.0]  # 20 deg through +-180, not 340 deg through 0
    write_reference(tmp_path / "r.csv", table, {})
    ref = read_reference(tmp_path / "r.csv")
    assert math.degrees(ref.at(0.5)[2]) == pytest.approx(-180.0)
    assert math.degrees(ref.at(0.25)[2]) == pytest.approx(175.0)
    assert math.degrees(ref.at(0.75)[2]) == pytest.approx(-175.0)


def test_the_look_up_of_many_times_is_the_look_up_of_each_to_the_bit(tmp_path):
    """``at_times`` (the simulation's look-up of a whole flight) gives, row by row, what ``at``
    gives at that time: before the table, on and between its rows, across +-180 deg, past its end."""
    table = _table(9)
    table["chi_deg"] = np.linspace(150.0, 230.0, 9)       # wrapped: crosses 180 deg
    write_reference(tmp_path / "r.csv", table, {})
    ref = read_reference(tmp_path / "r.csv", ("alpha_rad", "mu_rad", "chi_rad", "v_mps", "alpha_dot_rps"))
    times = np.concatenate(([-1.0], np.linspace(0.0, 2.0, 9), np.arange(0.0, 2.5, 1.0 / 120.0)))
    rows = ref.at_times(times)
    assert rows.shape == (len(times), 5)
    for t_s, row in zip(times, rows):
        assert tuple(row.tolist()) == ref.at(t_s)
