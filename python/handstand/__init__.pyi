"""handstand: biomechanics of the press handstand (Prassas 1988) in Python.

Joint forces and torques, balance and phases of a digitized or simulated press, from a
three-link model pinned at the wrist: the computation, options and messages of the
``handstand`` command line. Keyword options are its flags with ``_`` for ``-``. The example
presses in ``examples/`` are SYNTHETIC (made by this project's model), not measurements.
"""

import os
import pathlib
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

from ._handstand import Analysis as Analysis
from ._handstand import HandstandError as HandstandError
from ._handstand import Subject as Subject
from ._handstand import Trial as Trial
from ._handstand import __version__ as __version__

__all__: List[str]

PathLike = Union[str, os.PathLike[str]]
SubjectLike = Union[Subject, Dict[str, Any], PathLike]

def read_trial(
    path: PathLike,
    *,
    subject: Optional[SubjectLike] = None,
    format: Optional[str] = None,
    units: Optional[str] = None,
    fps: Optional[float] = None,
    markers: Optional[Mapping[str, str]] = None,
    side: Optional[str] = None,
    plane: Optional[str] = None,
    scale: Optional[float] = None,
    calibrate: Optional[Tuple[float, float, float, float, float]] = None,
    calibrate_from_subject: bool = False,
    trust_invalid: bool = False,
    min_confidence: Optional[float] = None,
    person: Optional[Union[int, str]] = None,
    image_size: Optional[Tuple[float, float]] = None,
    hampel: Optional[Tuple[int, float]] = None,
    hip_centre: Optional[str] = None,
    shoulder_offset: Optional[float] = None,
    static_trial: Optional[PathLike] = None,
    variation: Optional[str] = None,
    model: Optional[str] = None,
    overlay_every: Optional[int] = None,
    max_gap: int = 5,
) -> Trial:
    """Reads a trial in any format ``handstand analyze`` reads (handstand CSV, OpenSim TRC,
    C3D, an OpenPose folder, MediaPipe CSV/JSON, Kinovea), through the same preprocessing.
    ``units``: m, cm, mm or px (px needs ``scale``, ``calibrate`` or
    ``calibrate_from_subject`` with ``subject``); ``markers``: joint -> marker name, e.g.
    {"wrist": "LWrist"}; ``side``: right, left or mean; ``plane``: auto, xy, xz, yz;
    ``calibrate``: (X1, Y1, X2, Y2, METRES); ``person``: "auto" or an OpenPose index;
    ``image_size``: (width, height) px for MediaPipe; ``hampel``: (half_window, n_sigmas);
    ``hip_centre``: "harrington" or "davis", the hip centre regression of 3D pelvis markers;
    ``shoulder_offset``: mm, the shoulder centre below the acromion marker; ``static_trial``:
    a static TRC/C3D of the same markers that measures both; ``max_gap``: longest run of
    missing frames filled; ``variation``: "pike" (the only one a Trial holds; simulate takes
    "bent-arm" too, docs/VARIATIONS.md). A video file or a folder of numbered PNG/JPEG frames (with
    ``fps``) is read through BlazePose keypoints (docs/VIDEO.md): ``model``: "full" or
    "lite"; ``overlay_every``: an overlay picture each N-th frame (where pictures are written). Raises HandstandError with the
    file, line and column at fault, FileNotFoundError for a missing file."""

def analyze(
    trial: Union[Trial, PathLike],
    subject: Optional[SubjectLike] = None,
    *,
    out: Optional[PathLike] = None,
    sto: bool = False,
    trc: bool = False,
    cutoff: Union[float, str] = 2,
    facing: str = "auto",
    ip_time: Optional[float] = None,
    ghjf_time: Optional[float] = None,
    fp_time: Optional[float] = None,
    phase_threshold: float = 0.05,
    uncertainty: Optional[int] = None,
    seed: int = 1,
    noise_mm: Optional[float] = None,
    segment_sd: Union[float, str] = "published",
    cutoff_sd: float = 0.25,
    format: Optional[str] = None,
    units: Optional[str] = None,
    fps: Optional[float] = None,
    markers: Optional[Mapping[str, str]] = None,
    side: Optional[str] = None,
    plane: Optional[str] = None,
    scale: Optional[float] = None,
    calibrate: Optional[Tuple[float, float, float, float, float]] = None,
    calibrate_from_subject: bool = False,
    trust_invalid: bool = False,
    min_confidence: Optional[float] = None,
    person: Optional[Union[int, str]] = None,
    image_size: Optional[Tuple[float, float]] = None,
    hampel: Optional[Tuple[int, float]] = None,
    hip_centre: Optional[str] = None,
    shoulder_offset: Optional[float] = None,
    static_trial: Optional[PathLike] = None,
    variation: Optional[str] = None,
    model: Optional[str] = None,
    overlay_every: Optional[int] = None,
    max_gap: int = 5,
) -> Analysis:
    """Analyses a press as ``handstand analyze``: joint forces and torques, balance, phases.
    ``trial``: a Trial or a trial file (then the reader options of ``read_trial`` apply);
    ``subject``: a Subject, a dict with a subject file's keys (``{"mass_kg": 64.0,
    "arms": {"length_m": 0.58}}``) or a subject file. ``cutoff``: Hz, "auto" or "none";
    ``facing``: "auto", "+x" or "-x"; ``ip_time``/``ghjf_time``/``fp_time``: events given
    instead of detected; ``uncertainty``: draws for 5-95 % bands (``seed``, ``noise_mm``,
    ``segment_sd``, ``cutoff_sd``). ``out`` also writes the CLI's files (``sto``/``trc``
    add OpenSim's). Computes with the GIL released."""

class Output:
    """The files a command wrote, read back."""

    out: Optional[str]
    """The folder written, or None when the command ran in a temporary folder."""
    files: Dict[str, bytes]
    """Relative path -> content of every file written."""
    def __init__(self, out: Optional[str], files: Dict[str, bytes]) -> None: ...
    @property
    def json(self) -> Dict[str, Any]:
        """The .json files, parsed."""
    @property
    def tables(self) -> Dict[str, Any]:
        """The .csv files as DataFrames (dicts of numpy arrays without pandas)."""
    @property
    def summary(self) -> Optional[Dict[str, Any]]:
        """The top-level summary.json, if the command writes one."""
    def to_files(self, dir: PathLike) -> List[pathlib.Path]:
        """Writes every file into ``dir``; returns the paths."""

def simulate(
    *,
    subject: SubjectLike,
    plan: Optional[PathLike] = None,
    like: Optional[PathLike] = None,
    hip_reduction: Optional[Union[float, List[float]]] = None,
    sim_rate: Optional[float] = None,
    out: Optional[PathLike] = None,
    quiet: bool = True,
    cutoff: Union[float, str] = 2,
    facing: str = "auto",
    ip_time: Optional[float] = None,
    ghjf_time: Optional[float] = None,
    fp_time: Optional[float] = None,
    phase_threshold: float = 0.05,
    format: Optional[str] = None,
    units: Optional[str] = None,
    fps: Optional[float] = None,
    markers: Optional[Mapping[str, str]] = None,
    side: Optional[str] = None,
    plane: Optional[str] = None,
    scale: Optional[float] = None,
    calibrate: Optional[Tuple[float, float, float, float, float]] = None,
    calibrate_from_subject: bool = False,
    trust_invalid: bool = False,
    min_confidence: Optional[float] = None,
    person: Optional[Union[int, str]] = None,
    image_size: Optional[Tuple[float, float]] = None,
    hampel: Optional[Tuple[int, float]] = None,
    hip_centre: Optional[str] = None,
    shoulder_offset: Optional[float] = None,
    static_trial: Optional[PathLike] = None,
    variation: Optional[str] = None,
    model: Optional[str] = None,
    overlay_every: Optional[int] = None,
    max_gap: int = 5,
) -> Output:
    """``handstand simulate``: a smooth press from a ``plan`` or ``like`` a digitized press,
    and deeper-pike variants (``hip_reduction``, degrees). Model output, not a measurement."""

def optimize(
    *,
    subject: SubjectLike,
    ghjf_share: Union[float, str],
    like: Optional[PathLike] = None,
    time: Optional[float] = None,
    ip_shoulder: Optional[float] = None,
    ip_hip: Optional[float] = None,
    hip_min: Optional[float] = None,
    objective: Optional[str] = None,
    rate: Optional[float] = None,
    spans: Optional[int] = None,
    starts: Optional[int] = None,
    out: Optional[PathLike] = None,
    quiet: bool = True,
    cutoff: Union[float, str] = 2,
    facing: str = "auto",
    ip_time: Optional[float] = None,
    ghjf_time: Optional[float] = None,
    fp_time: Optional[float] = None,
    phase_threshold: float = 0.05,
    format: Optional[str] = None,
    units: Optional[str] = None,
    fps: Optional[float] = None,
    markers: Optional[Mapping[str, str]] = None,
    side: Optional[str] = None,
    plane: Optional[str] = None,
    scale: Optional[float] = None,
    calibrate: Optional[Tuple[float, float, float, float, float]] = None,
    calibrate_from_subject: bool = False,
    trust_invalid: bool = False,
    min_confidence: Optional[float] = None,
    person: Optional[Union[int, str]] = None,
    image_size: Optional[Tuple[float, float]] = None,
    hampel: Optional[Tuple[int, float]] = None,
    hip_centre: Optional[str] = None,
    shoulder_offset: Optional[float] = None,
    static_trial: Optional[PathLike] = None,
    variation: Optional[str] = None,
    model: Optional[str] = None,
    overlay_every: Optional[int] = None,
    max_gap: int = 5,
) -> Output:
    """``handstand optimize``: the optimal press from an initial position to the handstand
    (least effort or smallest peak shoulder torque), balance exact. Model output."""

def strength(
    trial: PathLike,
    *,
    subject: SubjectLike,
    capacity: PathLike,
    time: Optional[float] = None,
    hip_min: Optional[float] = None,
    ghjf_share: Optional[Union[float, str]] = None,
    rate: Optional[float] = None,
    out: Optional[PathLike] = None,
    quiet: bool = True,
    cutoff: Union[float, str] = 2,
    facing: str = "auto",
    ip_time: Optional[float] = None,
    ghjf_time: Optional[float] = None,
    fp_time: Optional[float] = None,
    phase_threshold: float = 0.05,
    format: Optional[str] = None,
    units: Optional[str] = None,
    fps: Optional[float] = None,
    markers: Optional[Mapping[str, str]] = None,
    side: Optional[str] = None,
    plane: Optional[str] = None,
    scale: Optional[float] = None,
    calibrate: Optional[Tuple[float, float, float, float, float]] = None,
    calibrate_from_subject: bool = False,
    trust_invalid: bool = False,
    min_confidence: Optional[float] = None,
    person: Optional[Union[int, str]] = None,
    image_size: Optional[Tuple[float, float]] = None,
    hampel: Optional[Tuple[int, float]] = None,
    hip_centre: Optional[str] = None,
    shoulder_offset: Optional[float] = None,
    static_trial: Optional[PathLike] = None,
    variation: Optional[str] = None,
    model: Optional[str] = None,
    overlay_every: Optional[int] = None,
    max_gap: int = 5,
) -> Output:
    """``handstand strength``: a film's joint torques against the gymnast's capacities, and
    those of the best press from the same start: feasible, coordination or strength."""

def study(
    *,
    press: Optional[List[str]] = None,
    hip_reduction: Optional[Union[float, List[float]]] = None,
    sim_rate: Optional[float] = None,
    uncertainty: Optional[int] = None,
    seed: int = 1,
    out: Optional[PathLike] = None,
    quiet: bool = True,
    cutoff: Union[float, str] = 2,
    facing: str = "auto",
    ip_time: Optional[float] = None,
    ghjf_time: Optional[float] = None,
    fp_time: Optional[float] = None,
    phase_threshold: float = 0.05,
    format: Optional[str] = None,
    units: Optional[str] = None,
    fps: Optional[float] = None,
    markers: Optional[Mapping[str, str]] = None,
    side: Optional[str] = None,
    plane: Optional[str] = None,
    scale: Optional[float] = None,
    calibrate: Optional[Tuple[float, float, float, float, float]] = None,
    calibrate_from_subject: bool = False,
    trust_invalid: bool = False,
    min_confidence: Optional[float] = None,
    person: Optional[Union[int, str]] = None,
    image_size: Optional[Tuple[float, float]] = None,
    hampel: Optional[Tuple[int, float]] = None,
    hip_centre: Optional[str] = None,
    shoulder_offset: Optional[float] = None,
    static_trial: Optional[PathLike] = None,
    variation: Optional[str] = None,
    model: Optional[str] = None,
    overlay_every: Optional[int] = None,
    max_gap: int = 5,
) -> Output:
    """``handstand study``: the paper's whole study (Tables 1 and 2, Figures 2-8, findings,
    report.html) on the SYNTHETIC examples, or on ``press=["trial.csv,subject.toml", ...]``."""

class Batch:
    """Many analysed trials."""

    trials_csv: str
    """The text of trials.csv."""
    analyses: Dict[str, Analysis]
    """Folder name -> analysis."""
    errors: Dict[str, str]
    """Folder name -> why the trial failed."""
    def __init__(self, trials_csv: str, analyses: Dict[str, Analysis], errors: Dict[str, str]) -> None: ...
    @property
    def table(self) -> Any:
        """trials.csv as a DataFrame (a dict of numpy arrays without pandas)."""
    def to_files(self, dir: PathLike) -> List[pathlib.Path]:
        """Writes trials.csv and one folder per analysed trial."""

def analyze_many(
    paths: Union[PathLike, Iterable[PathLike]],
    subject: Optional[SubjectLike] = None,
    *,
    client: Any = None,
    on_error: str = "raise",
    cutoff: Union[float, str] = 2,
    facing: str = "auto",
    ip_time: Optional[float] = None,
    ghjf_time: Optional[float] = None,
    fp_time: Optional[float] = None,
    phase_threshold: float = 0.05,
    uncertainty: Optional[int] = None,
    seed: int = 1,
    noise_mm: Optional[float] = None,
    segment_sd: Union[float, str] = "published",
    cutoff_sd: float = 0.25,
    format: Optional[str] = None,
    units: Optional[str] = None,
    fps: Optional[float] = None,
    markers: Optional[Mapping[str, str]] = None,
    side: Optional[str] = None,
    plane: Optional[str] = None,
    scale: Optional[float] = None,
    calibrate: Optional[Tuple[float, float, float, float, float]] = None,
    calibrate_from_subject: bool = False,
    trust_invalid: bool = False,
    min_confidence: Optional[float] = None,
    person: Optional[Union[int, str]] = None,
    image_size: Optional[Tuple[float, float]] = None,
    hampel: Optional[Tuple[int, float]] = None,
    hip_centre: Optional[str] = None,
    shoulder_offset: Optional[float] = None,
    static_trial: Optional[PathLike] = None,
    variation: Optional[str] = None,
    model: Optional[str] = None,
    overlay_every: Optional[int] = None,
    max_gap: int = 5,
) -> Batch:
    """Analyses many trials as ``handstand analyze`` does with several (folders expanded, a
    same-named subject file beside a trial preferred): serially, or one task per trial on a
    Dask distributed ``client``. ``on_error``: "raise" or "keep"."""
