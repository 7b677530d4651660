"""simulate, optimize, strength and study from Python: the CLI's files, read back."""

import json
import subprocess

import pytest

import handstand

SUBJECT = "examples/subject1.toml"


def without_wall_time(summary):
    """A summary without "solve_s", the solver's wall time, which no two runs share."""
    if isinstance(summary, dict):
        return {k: without_wall_time(v) for k, v in summary.items() if k != "solve_s"}
    if isinstance(summary, list):
        return [without_wall_time(v) for v in summary]
    return summary


def cli_files(cli, tmp_path, *args):
    out = tmp_path / "cli"
    subprocess.run([cli, *args, "--out", str(out), "-q"], check=True)
    return out


def test_simulate_equals_cli(cli, tmp_path):
    out = cli_files(cli, tmp_path, "simulate", "--subject", SUBJECT, "--plan", "examples/plan.toml", "--hip-reduction", "10")
    r = handstand.simulate(subject=SUBJECT, plan="examples/plan.toml", hip_reduction=10)
    assert r.out is None
    assert r.files["timeseries.csv"] == (out / "timeseries.csv").read_bytes()
    assert r.summary == json.loads((out / "summary.json").read_text())
    table = r.tables["timeseries.csv"]
    assert table["T_shoulder_Nm"].abs().max() > 10


def test_optimize_writes_into_out(cli, tmp_path):
    args = dict(subject=SUBJECT, like="examples/subject1.csv", ghjf_share=0.35, spans=6, starts=1, rate=50)
    out = cli_files(cli, tmp_path, "optimize", "--subject", SUBJECT, "--like", "examples/subject1.csv",
                    "--ghjf-share", "0.35", "--spans", "6", "--starts", "1", "--rate", "50")
    r = handstand.optimize(out=tmp_path / "py", **args)
    assert r.out == str(tmp_path / "py")
    assert (tmp_path / "py" / "timeseries.csv").read_text() == (out / "timeseries.csv").read_text()
    expected = without_wall_time(json.loads((out / "summary.json").read_text()))
    assert without_wall_time(r.summary) == expected
    assert without_wall_time(json.loads((tmp_path / "py" / "summary.json").read_text())) == expected


def test_strength():
    """Subject 5's press fails for coordination (README, Study): the film exceeds the
    capacity (utilisation 1.402 at 1.88 s from IP), the best press
    from the same start does not. The CLI's debug build takes minutes for this, so the values
    are pinned instead of compared with it."""
    r = handstand.strength("examples/subject5.csv", subject="examples/subject5.toml",
                           capacity="examples/capacity.toml", rate=20)
    assert r.summary["verdict"] == "coordination"
    assert r.summary["film"]["max_utilisation"] == pytest.approx(1.4019585246235493, rel=1e-9)
    assert r.summary["film"]["max_time_from_ip_s"] == 1.875
    assert r.summary["trial"] == "examples/subject5.csv"
    assert any(name.startswith("optimal/") for name in r.files)


def test_study_of_one_press(tmp_path):
    r = handstand.study(press=["examples/subject1.csv,examples/subject1.toml"], sim_rate=50)
    assert "report.html" in r.files
    assert "table1.csv" in r.tables
    written = r.to_files(tmp_path)
    assert (tmp_path / "report.html").read_bytes() == r.files["report.html"]
    assert len(written) == len(r.files)


def test_command_errors():
    with pytest.raises(handstand.HandstandError, match="ghjf_share="):
        handstand.optimize(subject=SUBJECT, time=6.0)
    with pytest.raises(TypeError, match="simulate\\(\\) got an unexpected keyword argument 'plann'"):
        handstand.simulate(subject=SUBJECT, plann="examples/plan.toml")


def test_the_bent_arm_press(cli, tmp_path):
    """simulate takes variation= as the CLI does; the Trial and Analysis objects hold the
    pike press only and say where the bent-arm press is analysed."""
    out = cli_files(cli, tmp_path, "simulate", "--subject", SUBJECT, "--plan", "examples/plan.toml",
                    "--variation", "bent-arm")
    r = handstand.simulate(subject=SUBJECT, plan="examples/plan.toml", variation="bent-arm")
    assert r.files["timeseries.csv"] == (out / "timeseries.csv").read_bytes()
    assert r.summary["variation"] == "bent-arm"
    assert "T_elbow_Nm" in r.tables["timeseries.csv"]
    with pytest.raises(handstand.HandstandError, match="--variation bent-arm"):
        handstand.analyze("examples/bent-arm/press.csv", "examples/bent-arm/press.toml", variation="bent-arm")
    with pytest.raises(handstand.HandstandError, match="three links"):
        handstand.read_trial("examples/bent-arm/press.csv", variation="bent-arm")
