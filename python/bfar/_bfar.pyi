"""bfar: bounded false-alarm-rate radar detection and odometry (C++ core)"""

from typing import Any

import numpy
import numpy.typing
from collections.abc import Sequence as _Sequence
import os
import pathlib
from typing import Annotated

import numpy
from numpy.typing import NDArray

def pfa_ub(scale: float, *, estimator: str = 'ca', train: int = 20, rank: int | None = None, trim: tuple[int, int] = (0, 0), cells: tuple[int, int] | None = None, convention: str = 'mean') -> float:
    """
    False-alarm upper bound E[exp(-a Z / mu)] (b = 0) for scale a in `convention` ("mean": the detector's; "sum": the paper's). The paper's Pfa_ub column is pfa_ub(a, estimator="ca", train=10, convention="sum").
    """

def pfa(scale: float, offset: float, noise_power: float, *, estimator: str = 'ca', train: int = 20, rank: int | None = None, trim: tuple[int, int] = (0, 0), cells: tuple[int, int] | None = None, convention: str = 'mean') -> float:
    """
    Pfa = pfa_ub(a) * exp(-b / noise_power); b and noise_power in power units.
    """

def pd(scale: float, offset: float, noise_power: float, snr: float, *, estimator: str = 'ca', train: int = 20, rank: int | None = None, trim: tuple[int, int] = (0, 0), cells: tuple[int, int] | None = None, convention: str = 'mean') -> float:
    """Pd of a Swerling-I target of average SNR `snr` (linear, not dB)."""

def scale_for_pfa_ub(target: float, *, estimator: str = 'ca', train: int = 20, rank: int | None = None, trim: tuple[int, int] = (0, 0), cells: tuple[int, int] | None = None, convention: str = 'mean') -> float:
    """
    The scale a >= 0 (in `convention`) with pfa_ub(a) == target, target in (0, 1].
    """

class Detections:
    """
    Result of Detector.detect: mask (uint8, azimuths x bins), the detected cells as columns azimuth, bin (uint32), value (float32, the stored value) and range_m (float64, None without a resolution), ordered by azimuth then bin, and the threshold / noise maps (float32, NaN where nothing was tested) when asked for, else None.
    """

    @property
    def mask(self) -> numpy.typing.NDArray[Any]: ...

    @property
    def azimuth(self) -> numpy.typing.NDArray[Any]: ...

    @property
    def bin(self) -> numpy.typing.NDArray[Any]: ...

    @property
    def value(self) -> numpy.typing.NDArray[Any]: ...

    @property
    def range_m(self) -> numpy.typing.NDArray[Any] | None: ...

    @property
    def threshold(self) -> numpy.typing.NDArray[Any] | None: ...

    @property
    def noise(self) -> numpy.typing.NDArray[Any] | None: ...

    def __len__(self) -> int: ...

    def __repr__(self) -> str: ...

class Detector:
    """
    A detector (core/detector_config.hpp), built and validated once.

    Keyword arguments are DetectorConfig's fields and the CLI's detector options: detector bfar|cfar|kstrongest|fixed, estimator ca|go|so|os|tm, train and guard cells per side, min_train_cells, rank (OS), trim=(lo, hi) (TM), scale a (mean convention) or pfa_ub (sets a from the false-alarm bound), offset b, domain raw|amplitude|power, k and z_min (kstrongest), min_range / max_range in metres, and backend (None: BFAR_BACKEND or the best supported). Raises ConfigError or BackendError.
    """

    def __init__(self, detector: str = 'bfar', *, estimator: str = 'ca', train: int = 20, guard: int = 2, min_train_cells: int | None = None, rank: int | None = None, trim: tuple[int, int] = (0, 0), scale: float | None = None, pfa_ub: float | None = None, offset: float = 0.0, domain: str = 'raw', k: int = 12, z_min: float = 55.0, min_range: float = 0.0, max_range: float | None = None, backend: str | None = None) -> None: ...

    def detect(self, scan: numpy.typing.NDArray[Any] | Scan, resolution: float | None = None, want_threshold: bool = False, want_noise: bool = False) -> Detections:
        """
        Detects on one scan: a 2-D uint8 or float32 array (rows = azimuths), read in place (rows must be contiguous; other dtypes raise TypeError), or a bfar.Scan (its resolution, angles and valid flags are used). resolution: metres per bin, for range_m and the range gate. Releases the GIL. Returns Detections.
        """

    def detect_batch(self, scans: numpy.typing.NDArray[Any] | _Sequence[numpy.typing.NDArray[Any] | Scan], resolution: float | None = None, threads: int = 0, want_threshold: bool = False, want_noise: bool = False) -> list[Detections]:
        """
        Detects on many scans at once (BatchDetector): a 3-D array (scans, azimuths, bins) or a list of 2-D arrays or bfar.Scan of one dtype, in parallel over `threads` (0: BFAR_THREADS or all cores). Results equal detect() scan by scan. Returns a list.
        """

    @property
    def backend(self) -> str:
        """The backend's name."""

    @property
    def scale(self) -> float:
        """a (mean convention), also when set through pfa_ub."""

    def __repr__(self) -> str: ...

def backends() -> list[tuple[str, bool, bool, str]]:
    """
    Every compiled backend, best first, as (name, supported, active, description).
    """

class Scan:
    """
    One polar scan with its metadata: data (uint8 or float32, azimuths x bins), per azimuth timestamps_us (int64, 0 where unknown), angles_rad (float64) and valid (uint8, 1 = measured); resolution_m and range_offset_m (bin i at (i + 0.5) * resolution_m + range_offset_m); the format and dataset preset it was read with; stamp_us and index in its sequence. Detector.detect and Odometry.process take it directly.
    """

    @property
    def data(self) -> numpy.typing.NDArray[Any]: ...

    @property
    def timestamps_us(self) -> numpy.typing.NDArray[Any]: ...

    @property
    def angles_rad(self) -> numpy.typing.NDArray[Any]: ...

    @property
    def valid(self) -> numpy.typing.NDArray[Any]: ...

    @property
    def resolution_m(self) -> float: ...

    @property
    def range_offset_m(self) -> float: ...

    @property
    def format(self) -> str: ...

    @property
    def preset(self) -> str: ...

    @property
    def stamp_us(self) -> int: ...

    @property
    def index(self) -> int: ...

    def __repr__(self) -> str: ...

def read_scan(path: str | os.PathLike, *, format: str = 'auto', resolution: float | None = None) -> Scan:
    """
    Reads one scan file: format auto | oxford | boreas | mulran | radiate | npy (auto decides from the content and the folder). resolution overrides the preset's metres per bin. Returns a bfar.Scan. Raises IoError / FileNotFound naming the file.
    """

class Sequence:
    """
    A dataset sequence folder (Oxford, Boreas, MulRan, RADIATE): len(), seq[i] and iteration decode one scan at a time (bfar.Scan with stamp_us and index). Ground truth as arrays: relative_poses (T_{i-1<-i}) and absolute_poses (T_{ref<-i}), (n, 3) x, y, yaw with NaN rows where there is none.
    """

    def __init__(self, path: str | os.PathLike, *, format: str | None = None, resolution: float | None = None) -> None: ...

    def __len__(self) -> int: ...

    def __getitem__(self, arg: int, /) -> Scan: ...

    @property
    def format(self) -> str: ...

    @property
    def preset(self) -> str: ...

    @property
    def root(self) -> pathlib.Path: ...

    @property
    def stamps_us(self) -> numpy.typing.NDArray[Any]:
        """int64 stamp of every scan, µs."""

    @property
    def duration_s(self) -> float: ...

    @property
    def has_ground_truth(self) -> bool: ...

    @property
    def relative_poses(self) -> numpy.typing.NDArray[Any]: ...

    @property
    def absolute_poses(self) -> numpy.typing.NDArray[Any]: ...

    @property
    def problems(self) -> list[str]: ...

    def __repr__(self) -> str: ...

class Odometry:
    """
    CFEAR-style radar odometry (odometry/odometry.hpp) from a published preset: cfear1 | cfear2 | cfear3 for dataset oxford | mulran | boreas. detector: a bfar.Detector replacing the preset's; backend: its backend name. grid_resolution_m, resample_factor, window_size, cost: CFEAR's r, f, s and residual (p2l | p2d | p2p) instead of the preset's (r is also the association distance); keyframe_resample_factor: the keyframes' own sampling grid r / F (0: f). Feed scans in order with process().
    """

    def __init__(self, preset: str = 'cfear3', *, dataset: str = 'oxford', detector: Detector | None = None, backend: str | None = None, grid_resolution_m: float | None = None, resample_factor: float | None = None, keyframe_resample_factor: float | None = None, window_size: int | None = None, cost: str | None = None) -> None: ...

    def process(self, scan: numpy.typing.NDArray[Any] | Scan, stamp_us: int | None = None, *, resolution: float | None = None) -> object:
        """
        Processes the next scan (a bfar.Scan, or a 2-D array with stamp_us and resolution). Releases the GIL. Returns a record: index, stamp_us, reference_us, pose and relative (x, y, yaw), velocity (vx, vy, omega), degenerate, keyframe, faults (the names of the scan's faults: blank, saturated, invalid_azimuths, azimuth_order, duplicate; a flagged scan's pose is the prediction), status, converged, rounds, iterations, correspondences, inliers, final_cost, points, surface_points, timings_ms.
        """

    def reset(self) -> None:
        """Back to the state before the first scan."""

    @property
    def pose(self) -> tuple:
        """T_{world<-last scan} as (x, y, yaw)."""

    @property
    def scans(self) -> int:
        """Scans processed."""

def run_odometry(sequence: str | os.PathLike | Sequence, *, preset: str = 'cfear3', dataset: str | None = None, detector: Detector | None = None, backend: str | None = None, grid_resolution_m: float | None = None, resample_factor: float | None = None, keyframe_resample_factor: float | None = None, window_size: int | None = None, cost: str | None = None, threads: int = 1, begin: int = 0, end: int | None = None, every: int = 1, lengths_m: _Sequence[float] | None = None, step: int | None = None, skip_bad: bool = False) -> object:
    """
    Runs odometry over a whole sequence (a path or a bfar.Sequence; eval/sequence_run.hpp) with `threads` detection workers, and evaluates it against the ground truth. dataset: the preset's dataset (None: the sequence's format). grid_resolution_m, resample_factor, keyframe_resample_factor, window_size, cost: as for Odometry. begin / end / every: scans begin, begin + every, ... before end (every > 1: a lower frame rate, the ground truth composed across the skipped scans). lengths_m / step: KITTI drift segment lengths and start step. skip_bad: skip a scan that cannot be read or that the odometry rejects (its stamps out of order), listing it in `skipped`, instead of raising (IoError / InputError naming the file). Releases the GIL. Returns a record: poses (n, 3), stamps_us, ground_truth (m, 3), ground_truth_stamps_us, frames, degenerate, keyframes, mean_detections, mean_surface_points, hz, wall_s and metrics (None without ground truth): drift_trans_pct, drift_rot_deg_per_100m, drift_segments, ate_m, ate_unaligned_m, rpe_trans_rmse_m, rpe_rot_rmse_deg, rpe_trans_mean_pct, length_m; flagged (a record per scan with a fault: index, stamp_us, faults) and skipped (a record per scan that could not be read: index, path, reason).
    """

def simulate(scenario: str = 'urban', *, frames: int = 100, seed: int = 1, length_m: float | None = None, speed_mps: float | None = None, first_stamp_us: int | None = None, out: str | os.PathLike | None = None, threads: int = 0, force: bool = False) -> object:
    """
    Simulates a drive (sim/simulator.hpp): scenario urban | highway | open | tunnel. Without `out`: a record with scans (frames, azimuths, bins) uint8, poses (frames, 3) T_{world<-scan} at the sweep's middle, stamps_us (first azimuth), reference_us, resolution_m, length_m, duration_s. With `out`: writes an Oxford-format sequence there (force replaces a non-empty folder) and returns its summary. threads: 0 = BFAR_THREADS or all cores. Releases the GIL.
    """

def kitti_drift(estimate: Annotated[NDArray[numpy.float64], dict(shape=(None, 3), order='C', device='cpu', writable=False)], ground_truth: Annotated[NDArray[numpy.float64], dict(shape=(None, 3), order='C', device='cpu', writable=False)], *, lengths_m: _Sequence[float] | None = None, step: int = 10) -> object:
    """
    KITTI drift of an estimate against its ground truth, both (n, 3) float64 arrays of absolute poses (x, y, yaw), row i the same frame: segments of lengths_m (default 100 to 800 m) along the ground-truth path, one start every `step` frames. Returns segments, trans_err_pct and rot_err_deg_per_100m (None without segments), path_length_m and per_length (one record per length).
    """

def ate(estimate: Annotated[NDArray[numpy.float64], dict(shape=(None, 3), order='C', device='cpu', writable=False)], ground_truth: Annotated[NDArray[numpy.float64], dict(shape=(None, 3), order='C', device='cpu', writable=False)], *, align: bool = True) -> object:
    """
    Absolute trajectory error of (n, 3) pose arrays (x, y, yaw): RMSE of the positions after the least-squares SE(2) alignment (align=False: as given). Returns frames, rmse_m, mean_m, max_m, alignment (x, y, yaw) and errors_m per frame.
    """

def rpe(estimate: Annotated[NDArray[numpy.float64], dict(shape=(None, 3), order='C', device='cpu', writable=False)], ground_truth: Annotated[NDArray[numpy.float64], dict(shape=(None, 3), order='C', device='cpu', writable=False)], *, delta: int = 1) -> object:
    """
    Relative pose error over frame pairs (k, k + delta) of (n, 3) pose arrays: mean, RMSE and worst translation (m, and % of the ground truth's motion) and rotation (degrees), and the per-pair arrays; None when there are fewer than delta + 1 frames.
    """

class Error(Exception): ...
class ConfigError(Error, ValueError):
    field: str
    value: str
    reason: str
class InputError(Error, ValueError): ...
class IoError(Error, OSError):
    problem: str
class FileNotFound(IoError, FileNotFoundError): ...
class BackendError(Error, RuntimeError): ...
