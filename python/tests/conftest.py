"""Fixtures: the repository's examples and the `handstand` binary they are compared with."""

import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = [f"examples/subject{k}.csv" for k in range(1, 6)]


@pytest.fixture(autouse=True)
def in_repo(monkeypatch):
    """Paths as the README gives them, relative to the repository root, so that the
    summaries' "input" is the same string for the CLI and for Python."""
    monkeypatch.chdir(REPO)


@pytest.fixture(scope="session")
def cli():
    """The `handstand` binary of this checkout, built once, in the test profile `cargo test`
    builds it in (no second build of the tree)."""
    subprocess.run(["cargo", "build", "--quiet", "--profile", "test", "-p", "handstand-cli"], cwd=REPO, check=True)
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return str(target / "debug" / "handstand")


@pytest.fixture(scope="session")
def cli_analysis(cli, tmp_path_factory):
    """`handstand analyze EXAMPLE --subject SUBJECT --out DIR --sto --trc`, per example:
    (timeseries.csv text, summary.json as a dict, folder)."""
    results = {}
    for trial in EXAMPLES:
        out = tmp_path_factory.mktemp(pathlib.Path(trial).stem)
        subject = trial.replace(".csv", ".toml")
        subprocess.run(
            [cli, "analyze", trial, "--subject", subject, "--out", str(out), "--sto", "--trc", "-q"],
            cwd=REPO,
            check=True,
        )
        results[trial] = (
            (out / "timeseries.csv").read_text(),
            json.loads((out / "summary.json").read_text()),
            out,
        )
    return results
