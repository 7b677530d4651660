"""handstand: biomechanics of the press handstand (Prassas 1988) in Python.

Joint forces and torques, balance and phases of a digitized or simulated press, from a
three-link model pinned at the wrist; the same computation, options and messages as the
``handstand`` command line, with numpy arrays and pandas DataFrames in and out.

    >>> import handstand
    >>> a = handstand.analyze("examples/subject1.csv", subject="examples/subject1.toml")
    >>> a.summary["peak_shoulder_torque_Nm"]          # doctest: +SKIP
    >>> a.timeseries[["shoulder_angle_deg", "T_shoulder_Nm"]]   # doctest: +SKIP

Keyword options are the command line's flags with ``_`` for ``-``: ``cutoff="auto"`` is
``--cutoff auto``, ``trust_invalid=True`` is ``--trust-invalid``, a tuple is joined by commas
(``hampel=(5, 3)``), a dict of joints is ``JOINT=NAME,...`` (``markers={"wrist": "LWrist"}``),
a list repeats the flag. Bad input raises :class:`HandstandError` (a ``ValueError``) with the
command line's message, naming the file, line and column or key, and the keyword argument that
would help (``units="mm"`` where the command line says ``--units mm``); a missing file raises
``FileNotFoundError``. The example presses in ``examples/`` are SYNTHETIC (made by this
project's model), not measurements.
"""

from __future__ import annotations

import csv
import io
import os
import pathlib
import tempfile
from typing import Any, Dict, Iterable, List, Optional, Tuple, Union

from . import _handstand as _native
from ._handstand import Analysis, HandstandError, Subject, Trial, __version__

__all__ = [
    "Analysis",
    "Batch",
    "HandstandError",
    "Output",
    "PathLike",
    "Subject",
    "SubjectLike",
    "Trial",
    "__version__",
    "analyze",
    "analyze_many",
    "optimize",
    "read_trial",
    "simulate",
    "strength",
    "study",
]

PathLike = Union[str, "os.PathLike[str]"]
# A subject: a Subject, a dict with a subject file's keys, or the path of a subject file.
SubjectLike = Union[Subject, Dict[str, Any], PathLike]

# Options naming input files: a missing one is FileNotFoundError before the command runs.
_PATH_OPTIONS = ("subject", "plan", "like", "capacity")


def _text(key: str, value: Any) -> str:
    """One flag value as the command line spells it."""
    if isinstance(value, dict):
        return ",".join(f"{k}={v}" for k, v in value.items())
    if isinstance(value, tuple):
        joiner = "x" if key == "image_size" else ","
        return joiner.join(str(v) for v in value)
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return str(value)


def _flags(function: str, command: str, options: Dict[str, Any]) -> List[str]:
    """``options`` as the flags of ``command``; an unknown keyword is a TypeError, as for
    any Python function."""
    known = set(_native.option_names(command))
    argv: List[str] = []
    for key, value in options.items():
        if key not in known:
            raise TypeError(f"{function}() got an unexpected keyword argument '{key}'")
        if value is None or value is False:
            continue
        flag = "--" + key.replace("_", "-")
        if value is True:
            argv.append(flag)
            continue
        for v in value if isinstance(value, list) else [value]:
            argv.append(f"{flag}={_text(key, v)}")
    return argv


def _require(path: Any) -> None:
    if isinstance(path, (str, os.PathLike)) and not os.path.exists(path):
        raise FileNotFoundError(2, "No such file or directory", os.fspath(path))


def _numbers_or_text(cells: List[str]) -> Any:
    import numpy as np

    try:
        return np.array([float(c) if c != "" else float("nan") for c in cells])
    except ValueError:
        return np.array(cells, dtype=object)


def _table(text: str) -> Any:
    """A CSV text as a pandas DataFrame, or without pandas a dict of numpy arrays."""
    try:
        import pandas as pd
    except ImportError:
        rows = list(csv.reader(io.StringIO(text)))
        header, body = rows[0], rows[1:]
        return {name: _numbers_or_text([r[i] for r in body]) for i, name in enumerate(header)}
    return pd.read_csv(io.StringIO(text), keep_default_na=False, na_values=[""])


def read_trial(path: PathLike, *, subject: Optional[SubjectLike] = None, **options: Any) -> Trial:
    """Reads a trial in any format ``handstand analyze`` reads (handstand CSV, OpenSim TRC,
    C3D, an OpenPose folder, MediaPipe CSV/JSON, Kinovea), through the same preprocessing.

    Options are the reader's flags: ``format``, ``units`` (m, cm, mm, px), ``fps``,
    ``markers`` (dict joint -> marker name), ``side``, ``plane``, ``scale``, ``calibrate``
    (X1, Y1, X2, Y2, METRES), ``calibrate_from_subject`` (needs ``subject``),
    ``trust_invalid``, ``min_confidence``, ``person``, ``image_size`` ((width, height)),
    ``hampel`` ((half_window, n_sigmas)), ``max_gap``.
    """
    argv = _flags("read_trial", "read_trial", options)
    return _native.read_trial(os.fspath(path), argv, subject)


def analyze(
    trial: Union[Trial, PathLike],
    subject: Optional[SubjectLike] = None,
    *,
    out: Optional[PathLike] = None,
    sto: bool = False,
    trc: bool = False,
    **options: Any,
) -> Analysis:
    """Analyses a press as ``handstand analyze`` does: joint forces and torques, balance,
    phases.

    ``trial`` is a :class:`Trial` or the path of a trial file (then the reader's options of
    :func:`read_trial` apply too); ``subject`` a :class:`Subject`, a dict with a subject
    file's keys (``{"mass_kg": 64.0, "arms": {"length_m": 0.58}}``) or the path of a subject
    file. Options: ``cutoff`` (Hz, "auto" or "none"), ``facing`` ("auto", "+x", "-x"),
    ``ip_time``, ``ghjf_time``, ``fp_time``, ``phase_threshold``, ``max_gap``, and the
    uncertainty bands: ``uncertainty`` (draws), ``seed``, ``noise_mm``, ``segment_sd``,
    ``cutoff_sd``. With ``out`` the CLI's files are written there too (``sto``/``trc`` add
    the OpenSim files); otherwise nothing is written.
    """
    if subject is None:
        raise TypeError("analyze() needs subject=: a handstand.Subject, a dict or a subject file")
    _require(subject)
    if isinstance(trial, Trial):
        reader = set(_native.option_names("read_trial")) & set(options)
        if reader:
            raise TypeError(
                f"analyze(): {', '.join(sorted(reader))} apply to reading a file; give them to "
                "handstand.Trial or handstand.read_trial"
            )
    argv = _flags("analyze", "analyze", options)
    result = _native.analyze(trial, subject, argv)
    if out is not None:
        result.to_files(out, sto=sto, trc=trc)
    return result


class Output:
    """The files a command wrote, read back: ``files`` (relative path -> bytes), with
    ``json`` (the .json files parsed), ``tables`` (the .csv files as DataFrames, or dicts of
    numpy arrays without pandas) and ``summary`` (the top-level summary.json, if any).
    ``out`` is the folder it wrote, or None when it ran in a temporary folder."""

    def __init__(self, out: Optional[str], files: Dict[str, bytes]) -> None:
        self.out = out
        self.files = files

    @classmethod
    def _read(cls, folder: str, out: Optional[str]) -> "Output":
        root = pathlib.Path(folder)
        files = {
            p.relative_to(root).as_posix(): p.read_bytes()
            for p in sorted(root.rglob("*"))
            if p.is_file() and not any(part.startswith(".") for part in p.relative_to(root).parts)
        }
        return cls(out, files)

    @property
    def json(self) -> Dict[str, Any]:
        import json

        return {k: json.loads(v) for k, v in self.files.items() if k.endswith(".json")}

    @property
    def tables(self) -> Dict[str, Any]:
        return {k: _table(v.decode()) for k, v in self.files.items() if k.endswith(".csv")}

    @property
    def summary(self) -> Optional[Dict[str, Any]]:
        return self.json.get("summary.json")

    def to_files(self, dir: PathLike) -> List[pathlib.Path]:
        """Writes every file into ``dir`` (created if missing); returns the paths."""
        written = []
        for name, data in self.files.items():
            path = pathlib.Path(dir, name)
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)
            written.append(path)
        return written

    def __repr__(self) -> str:
        return f"Output(out={self.out!r}, files={sorted(self.files)!r})"


def _run(command: str, positional: List[str], out: Optional[PathLike], options: Dict[str, Any]) -> Output:
    for key in _PATH_OPTIONS:
        _require(options.get(key))
    for p in positional:
        _require(p)
    quiet = options.pop("quiet", True)
    argv = [command, *positional, *_flags(command, command, options)]
    if quiet:
        argv.append("--quiet")
    if out is not None:
        _native.run_command(argv + [f"--out={os.fspath(out)}"])
        return Output._read(os.fspath(out), os.fspath(out))
    with tempfile.TemporaryDirectory(prefix="handstand-") as tmp:
        folder = os.path.join(tmp, "out")
        _native.run_command(argv + [f"--out={folder}"])
        return Output._read(folder, None)


def simulate(*, out: Optional[PathLike] = None, **options: Any) -> Output:
    """``handstand simulate``: a smooth press from a plan (``plan=``) or like a digitized
    press (``like=``), for ``subject=``; ``hip_reduction``, ``sim_rate`` and the analysis and
    reader options as for :func:`analyze`. Returns the files it writes (``out=`` keeps them
    there)."""
    return _run("simulate", [], out, options)


def optimize(*, out: Optional[PathLike] = None, **options: Any) -> Output:
    """``handstand optimize``: the optimal press to the handstand for ``subject=``
    (``ghjf_share`` required; ``like``, ``time``, ``ip_shoulder``, ``ip_hip``, ``hip_min``,
    ``objective``, ``rate``, ``spans``, ``starts``). Model output, not a measurement."""
    return _run("optimize", [], out, options)


def strength(trial: PathLike, *, out: Optional[PathLike] = None, **options: Any) -> Output:
    """``handstand strength``: a film's joint torques against the gymnast's capacities
    (``subject=``, ``capacity=``; ``time``, ``hip_min``, ``ghjf_share``, ``rate``):
    feasible, coordination or strength."""
    return _run("strength", [os.fspath(trial)], out, options)


def study(*, out: Optional[PathLike] = None, **options: Any) -> Output:
    """``handstand study``: the paper's whole study (Tables 1 and 2, Figures 2-8, findings,
    report.html) on the SYNTHETIC example presses, or on ``press=["trial.csv,subject.toml",
    ...]``; ``hip_reduction``, ``sim_rate``, ``uncertainty``, ``seed`` and the analysis
    options."""
    return _run("study", [], out, options)


class Batch:
    """Many analysed trials: ``table`` (trials.csv: one row per trial, as a DataFrame or a
    dict of numpy arrays), ``analyses`` (folder name -> :class:`Analysis`), ``errors``
    (folder name -> message) and ``trials_csv`` (the text of trials.csv)."""

    def __init__(self, trials_csv: str, analyses: Dict[str, Analysis], errors: Dict[str, str]) -> None:
        self.trials_csv = trials_csv
        self.analyses = analyses
        self.errors = errors

    @property
    def table(self) -> Any:
        return _table(self.trials_csv)

    def to_files(self, dir: PathLike) -> List[pathlib.Path]:
        """Writes trials.csv and one folder per analysed trial, as ``handstand analyze`` does
        with several trials."""
        root = pathlib.Path(dir)
        root.mkdir(parents=True, exist_ok=True)
        (root / "trials.csv").write_text(self.trials_csv)
        written = [root / "trials.csv"]
        for name, a in self.analyses.items():
            written.extend(pathlib.Path(p) for p in a.to_files(root / name))
        return written

    def __repr__(self) -> str:
        return f"Batch(trials={len(self.analyses) + len(self.errors)}, errors={len(self.errors)})"


def _analyze_task(trial: str, subject: Optional[SubjectLike], argv: List[str]) -> Tuple[Optional[Analysis], Optional[str]]:
    """One trial of :func:`analyze_many`: its analysis, or the message of why not (a task on
    a Dask worker returns it rather than failing the whole run)."""
    if subject is None:
        beside = pathlib.Path(trial).with_suffix(".toml")
        return None, f"{trial}: give subject= (or, with several trials, a {beside} beside it)"
    try:
        return _native.analyze(trial, subject, argv), None
    except (HandstandError, OSError) as e:
        return None, str(e)


def analyze_many(
    paths: Union[PathLike, Iterable[PathLike]],
    subject: Optional[SubjectLike] = None,
    *,
    client: Any = None,
    on_error: str = "raise",
    **options: Any,
) -> Batch:
    """Analyses many trials, as ``handstand analyze`` does with several: a folder of trial
    files stands for its files, and a subject file beside a trial with the same name
    (press.csv, press.toml) takes precedence over ``subject``.

    Serial without ``client``; with a Dask distributed ``Client`` each trial is a task on
    the cluster (paths must be readable by the workers) and the results are gathered.
    ``on_error="raise"`` raises :class:`HandstandError` naming every trial that failed;
    ``"keep"`` records them in ``errors`` and in the table's error column. Options as for
    :func:`analyze`.
    """
    if on_error not in ("raise", "keep"):
        raise ValueError(f"on_error must be 'raise' or 'keep', not {on_error!r}")
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    trials = [os.fspath(p) for p in _native.expand_trials([os.fspath(p) for p in paths])]
    argv = _flags("analyze_many", "analyze", options)
    several = len(trials) > 1
    subjects: List[Optional[SubjectLike]] = []
    for t in trials:
        beside = pathlib.Path(t).with_suffix(".toml")
        subjects.append(os.fspath(beside) if several and beside.is_file() else subject)
    if client is None:
        results = [_analyze_task(t, s, argv) for t, s in zip(trials, subjects)]
    else:
        futures = client.map(_analyze_task, trials, subjects, [argv] * len(trials), pure=False)
        results = client.gather(futures)
    names = _native.folder_names(trials)
    rows = [
        (t, n, a.summary_json if a is not None else None, e)
        for t, n, (a, e) in zip(trials, names, results)
    ]
    batch = Batch(
        _native.trials_table(rows),
        {n: a for n, (a, _) in zip(names, results) if a is not None},
        {n: e for n, (_, e) in zip(names, results) if e is not None},
    )
    if batch.errors and on_error == "raise":
        raise HandstandError(
            f"{len(batch.errors)} of {len(trials)} trials failed:\n"
            + "\n".join(batch.errors.values())
        )
    return batch
