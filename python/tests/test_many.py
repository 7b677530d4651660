"""analyze_many: the table of `handstand analyze` with several trials, serially and on a Dask
LocalCluster of two worker processes, with the same results."""

import pickle
import subprocess

import pytest

import handstand
from conftest import EXAMPLES


@pytest.fixture(scope="module")
def serial():
    return handstand.analyze_many(EXAMPLES)


def test_serial_equals_cli(cli, serial, tmp_path):
    """Each example's subject file lies beside it and is used, as the CLI does."""
    subprocess.run([cli, "analyze", *EXAMPLES, "--out", str(tmp_path), "-q"], check=True)
    assert serial.trials_csv == (tmp_path / "trials.csv").read_text()
    assert sorted(serial.analyses) == [f"subject{k}" for k in range(1, 6)]
    assert not serial.errors
    for name, a in serial.analyses.items():
        assert a.timeseries_csv == (tmp_path / name / "timeseries.csv").read_text()
    table = serial.table
    assert list(table["folder"]) == [f"subject{k}" for k in range(1, 6)]
    assert len(table) == 5
    written = serial.to_files(tmp_path / "py")
    assert (tmp_path / "py" / "trials.csv").read_text() == serial.trials_csv
    assert len(written) == 1 + 2 * 5


def test_folder_and_errors(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("time,wrist_x\n0,x\n")
    with pytest.raises(handstand.HandstandError, match="1 of 2 trials failed"):
        handstand.analyze_many([EXAMPLES[0], bad], subject="examples/subject1.toml")
    kept = handstand.analyze_many([EXAMPLES[0], bad], subject="examples/subject1.toml", on_error="keep")
    assert list(kept.analyses) == ["subject1"]
    assert str(bad) in kept.errors["bad"]
    assert str(bad) in list(kept.table["error"])[1]
    whole = handstand.analyze_many("examples")
    assert sorted(whole.analyses) == [f"subject{k}" for k in range(1, 6)]


def test_batch_pickles(serial):
    back = pickle.loads(pickle.dumps(serial))
    assert back.trials_csv == serial.trials_csv
    assert back.analyses["subject3"].summary == serial.analyses["subject3"].summary


def test_local_cluster_equals_serial(serial):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        on_cluster = handstand.analyze_many(EXAMPLES, client=client)
        assert len(client.scheduler_info()["workers"]) == 2
    assert on_cluster.trials_csv == serial.trials_csv
    assert on_cluster.analyses.keys() == serial.analyses.keys()
    for name, a in serial.analyses.items():
        assert on_cluster.analyses[name].timeseries_csv == a.timeseries_csv
        assert on_cluster.analyses[name].summary == a.summary
