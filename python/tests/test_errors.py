"""Errors: the CLI's messages, naming file, line and column or key, as HandstandError (a
ValueError); missing files as FileNotFoundError; unknown keywords as TypeError."""

import subprocess

import numpy as np
import pytest

import handstand
from conftest import EXAMPLES

SUBJECT = "examples/subject1.toml"
HEADER = "time,wrist_x,wrist_y,shoulder_x,shoulder_y,hip_x,hip_y,ankle_x,ankle_y\n"


def cli_message(cli, *args):
    """The CLI's error message, without its "error: " prefix."""
    r = subprocess.run([cli, *args], capture_output=True, text=True)
    assert r.returncode == 1
    return r.stderr.strip().removeprefix("error: ")


def test_error_is_a_value_error():
    assert issubclass(handstand.HandstandError, ValueError)


def test_bad_cell_names_line_and_column(cli, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text(HEADER + "0,0,0,0,0.5,0,1.0,0,1.9\n0.1,0,0,0,0.5,abc,1.0,0,1.9\n")
    with pytest.raises(handstand.HandstandError) as e:
        handstand.analyze(bad, subject=SUBJECT)
    assert str(e.value) == f"{bad}:3:6: column 'hip_x': 'abc' is not a number"
    assert str(e.value) == cli_message(cli, "analyze", str(bad), "--subject", SUBJECT, "--out", str(tmp_path / "o"))
    with pytest.raises(handstand.HandstandError, match=r"bad\.csv:3:6: column 'hip_x'"):
        handstand.read_trial(bad)


def test_bad_subject_names_the_key(cli, tmp_path):
    bad = tmp_path / "s.toml"
    bad.write_text("mass_kg = 70\ntable = \"nope\"\n")
    with pytest.raises(handstand.HandstandError) as e:
        handstand.analyze(EXAMPLES[0], subject=bad)
    assert "table" in str(e.value) and str(bad) in str(e.value)
    assert str(e.value) == cli_message(cli, "analyze", EXAMPLES[0], "--subject", str(bad), "--out", str(tmp_path / "o"))
    with pytest.raises(handstand.HandstandError, match="handstand.Subject: key 'mass_kg'"):
        handstand.Subject(mass_kg=float("nan"))
    with pytest.raises(handstand.HandstandError, match="'hands' is not a link"):
        handstand.Subject(70, lengths_m={"hands": 0.2})


def test_bad_option_value_is_the_cli_message(cli, tmp_path):
    with pytest.raises(handstand.HandstandError) as e:
        handstand.analyze(EXAMPLES[0], subject=SUBJECT, cutoff="-3")
    assert str(e.value) == "invalid value '-3' for 'cutoff=': '-3' is not a cutoff: give a positive number of Hz, auto or none"
    with pytest.raises(handstand.HandstandError, match="the frame rate must be a positive number"):
        handstand.read_trial(EXAMPLES[0], fps=-1.0)
    with pytest.raises(handstand.HandstandError, match="drop side="):
        handstand.read_trial(EXAMPLES[0], side="left")


def test_wrong_unit_names_the_unit_that_fits(cli, tmp_path):
    """The hint names the keyword a Python caller gives (units="mm"), where the command
    line's names its flag (--units mm); the rest of the message is the same."""
    trial = handstand.read_trial(EXAMPLES[0])
    with pytest.raises(handstand.HandstandError, match='give units="mm"\\)$'):
        handstand.Trial(trial.time_s, trial.coordinates * 1000)
    mm = tmp_path / "mm.csv"
    rows = [",".join(f"{v:.3f}" for v in [t, *(1000 * c)]) for t, c in zip(trial.time_s, trial.coordinates)]
    mm.write_text(HEADER + "\n".join(rows) + "\n")
    with pytest.raises(handstand.HandstandError) as e:
        handstand.read_trial(mm)
    message = cli_message(cli, "analyze", str(mm), "--subject", SUBJECT, "--out", str(tmp_path / "o"))
    assert message.endswith("(give --units mm)")
    assert str(e.value) == message.replace("(give --units mm)", '(give units="mm")')
    assert handstand.read_trial(mm, units="mm").coordinates == pytest.approx(trial.coordinates, abs=1e-6)
    with pytest.raises(handstand.HandstandError, match="give only one of scale=, calibrate= and calibrate_from_subject="):
        handstand.read_trial(mm, units="px", scale=0.001, calibrate_from_subject=True, subject=SUBJECT)


def test_a_bad_subject_dict_names_the_key():
    with pytest.raises(handstand.HandstandError, match="subject dict.*key 'mass_kg'"):
        handstand.analyze(EXAMPLES[0], subject={"mass_kg": "68"})
    with pytest.raises(handstand.HandstandError, match="subject dict: key 'arms.length_m': give a number or a string, not list"):
        handstand.analyze(EXAMPLES[0], subject={"mass_kg": 68.0, "arms": {"length_m": [0.6]}})
    with pytest.raises(handstand.HandstandError, match="subject dict.*'hands'"):
        handstand.analyze(EXAMPLES[0], subject={"mass_kg": 68.0, "hands": {"length_m": 0.2}})


def test_missing_files_are_file_not_found(tmp_path):
    missing = str(tmp_path / "nope.csv")
    for call in [
        lambda: handstand.analyze(missing, subject=SUBJECT),
        lambda: handstand.analyze(EXAMPLES[0], subject=str(tmp_path / "nope.toml")),
        lambda: handstand.read_trial(missing),
        lambda: handstand.Subject.from_file(tmp_path / "nope.toml"),
        lambda: handstand.simulate(subject=SUBJECT, plan=tmp_path / "plan.toml"),
        lambda: handstand.strength(missing, subject=SUBJECT, capacity="examples/capacity.toml"),
        lambda: handstand.analyze_many([missing], subject=SUBJECT),
    ]:
        with pytest.raises(FileNotFoundError):
            call()


def test_unknown_keyword_is_a_type_error():
    with pytest.raises(TypeError, match="analyze\\(\\) got an unexpected keyword argument 'cutof'"):
        handstand.analyze(EXAMPLES[0], subject=SUBJECT, cutof=3)
    with pytest.raises(TypeError, match="apply to reading a file"):
        handstand.analyze(handstand.read_trial(EXAMPLES[0]), subject=SUBJECT, units="mm")
    with pytest.raises(TypeError, match="needs subject="):
        handstand.analyze(EXAMPLES[0])


def test_bad_arrays():
    with pytest.raises(handstand.HandstandError, match=r"coordinates has shape \(3, 7\); give shape \(n, 8\)"):
        handstand.Trial(np.arange(3.0), np.zeros((3, 7)))
    with pytest.raises(handstand.HandstandError, match="4 times but 3 rows"):
        handstand.Trial(np.arange(4.0), np.zeros((3, 8)))
    trial = handstand.read_trial(EXAMPLES[0])
    t = trial.time_s.copy()
    t[7] = t[6]
    with pytest.raises(handstand.HandstandError, match="handstand.Trial: frame 7: time .* does not increase"):
        handstand.Trial(t, trial.coordinates)


def test_option_conflicts_name_keyword_arguments():
    """The application layer's messages about options name them as Python spells them."""
    with pytest.raises(handstand.HandstandError) as e:
        handstand.read_trial(EXAMPLES[0], subject=SUBJECT, scale=0.01, calibrate_from_subject=True)
    assert str(e.value) == "give only one of scale=, calibrate= and calibrate_from_subject="
