"""The native half of handstand (Rust, PyO3). Use the names re-exported by ``handstand``."""

import os
import pathlib
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

class HandstandError(ValueError):
    """A trial, subject or option that handstand cannot use; the message is the command
    line's, naming the file, line and column or key at fault."""

class Trial:
    """A press: times and the planar coordinates of wrist, shoulder, hip and ankle, in
    metres, after the reader's preprocessing (clock, link plausibility, outliers, gaps)."""

    coordinate_names: List[str]
    """The names of the eight columns of ``coordinates``."""

    def __init__(
        self,
        time_s: npt.ArrayLike,
        coordinates: npt.ArrayLike,
        *,
        units: str = "m",
        hampel: Optional[Tuple[int, float]] = None,
        max_gap: int = 5,
    ) -> None:
        """A trial from numpy arrays: ``time_s`` of shape (n,), ``coordinates`` of shape
        (n, 8) in the order wrist_x, wrist_y, shoulder_x, shoulder_y, hip_x, hip_y, ankle_x,
        ankle_y, in ``units`` (m, cm or mm). NaN marks a missing sample: runs of up to
        ``max_gap`` frames are filled by linear interpolation; ``hampel=(half_window,
        n_sigmas)`` removes outliers first. Checked as a file would be."""
    @property
    def time_s(self) -> npt.NDArray[np.float64]:
        """Times of the frames, s, shape (n,)."""
    @property
    def coordinates(self) -> npt.NDArray[np.float64]:
        """Coordinates, m, shape (n, 8), in the order of ``coordinate_names``."""
    @property
    def notes(self) -> List[str]:
        """What the reader noticed or decided (format, clock, units, plane, scale, markers)."""
    @property
    def source(self) -> str:
        """The file the trial was read from (``handstand.Trial`` for arrays)."""
    @property
    def synthetic(self) -> bool:
        """Whether the file declares the trial SYNTHETIC (made by a model, not measured)."""
    def __len__(self) -> int: ...

class Subject:
    """A gymnast: body mass, the segment table to scale, and optionally measured link
    lengths. Checked like a subject file: errors name the key."""

    def __init__(
        self,
        mass_kg: float,
        table: str = "dempster",
        lengths_m: Optional[Union[Mapping[str, float], Sequence[float]]] = None,
        name: Optional[str] = None,
    ) -> None:
        """``mass_kg``, the segment ``table`` (dempster, de_leva_male, de_leva_female),
        optional measured link lengths ``lengths_m`` (a dict with keys arms, trunk, legs,
        or the three in that order) and a ``name`` for the summary."""
    @staticmethod
    def from_file(path: Union[str, os.PathLike[str]]) -> "Subject":
        """Reads a subject file (TOML: mass_kg, table, optional [arms], [trunk], [legs])."""
    @property
    def mass_kg(self) -> float:
        """Body mass, kg."""
    @property
    def name(self) -> Optional[str]:
        """The subject's name, if it has one."""
    @property
    def lengths_m(self) -> Dict[str, Optional[float]]:
        """The link lengths the subject gives, m (None: measured from the trial)."""
    @property
    def file(self) -> str:
        """The file the subject came from (``handstand.Subject`` for one made from keywords)."""
    def to_toml(self) -> str:
        """The subject file's text."""

class Analysis:
    """One analysed trial: its time series (the columns of timeseries.csv), its summary (the
    keys of summary.json) and the OpenSim files of ``handstand analyze --sto --trc``."""

    @property
    def timeseries(self) -> Any:
        """A pandas DataFrame with the columns of timeseries.csv when pandas is installed,
        else ``columns`` (a dict of numpy arrays)."""
    @property
    def columns(self) -> Dict[str, npt.NDArray[Any]]:
        """The columns of timeseries.csv as numpy arrays (numbers as printed there, 6
        decimals; empty cells NaN; the phase as text)."""
    @property
    def summary(self) -> Dict[str, Any]:
        """A dict with the keys of summary.json."""
    @property
    def timeseries_csv(self) -> str:
        """The text of timeseries.csv."""
    @property
    def summary_json(self) -> str:
        """The text of summary.json."""
    def to_files(
        self, dir: Union[str, os.PathLike[str]], *, sto: bool = False, trc: bool = False
    ) -> List[pathlib.Path]:
        """Writes timeseries.csv and summary.json into ``dir`` (created if missing), as
        ``handstand analyze --out dir``; ``sto`` adds angles.sto and loads.sto, ``trc``
        markers.trc. Returns the paths written."""

def read_trial(path: Union[str, os.PathLike[str]], argv: List[str], subject: Any = None) -> Trial:
    """Reads a trial file with its reader options as command-line flags."""

def analyze(trial: Any, subject: Any, argv: List[str]) -> Analysis:
    """Analyses a Trial or a trial file with ``handstand analyze``'s options as flags."""

def run_command(argv: List[str]) -> None:
    """Runs a command of the ``handstand`` binary, ``argv`` after the program name."""

def option_names(command: str) -> List[str]:
    """The keyword arguments a command takes (flag names with ``_`` for ``-``)."""

def trials_table(rows: List[Tuple[str, str, Optional[str], Optional[str]]]) -> str:
    """trials.csv for (input, folder, summary.json text or None, error or None) rows."""

def expand_trials(paths: List[str]) -> List[str]:
    """The trials that paths name, folders expanded as ``handstand analyze`` does."""

def folder_names(trials: List[str]) -> List[str]:
    """A unique folder name per trial (its file stem)."""

def _trial_from_state(*state: Any) -> Trial: ...
def _subject_from_toml(file: str, toml: str) -> Subject: ...
def _analysis_from_state(*state: str) -> Analysis: ...
