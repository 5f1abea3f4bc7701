"""Shared fixtures: synthetic dataset folders in the shared dataset's layout.

The tests solve the whole-body QP in their own process (the command line, run in-process
or as a subprocess, would otherwise solve it in a second one: `drake_carry.cores`); the
tests of that second process ask for it."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from drake_carry.cores import CONTROLLER_PROCESS_VARIABLE
from drake_carry.study.data import DATA_ENV_VAR, Dataset, MeanTrajectory

os.environ[CONTROLLER_PROCESS_VARIABLE] = "off"

SHARED_FOLDER = Path(__file__).resolve().parents[2] / "shared" / "data" / "carriage"


def write_mean_file(folder: Path, name: str, table: np.ndarray, n_trials: int = 10,
                    subject_offset: float = 0.9) -> Path:
    """One `<name>_mean.json` with the table poses and two subjects beside it."""
    def group(poses: np.ndarray) -> dict:
        return {"nb": n_trials, "x": poses[:, 0].tolist(), "y": poses[:, 1].tolist(),
                "Orientation_Globale": poses[:, 2].tolist(),
                "Orientation_Locale": np.zeros(len(poses)).tolist()}

    normal = np.column_stack([-np.sin(table[:, 2]), np.cos(table[:, 2]), np.zeros(len(table))])
    key = "Orientation_Table_End : 0.0" if name.endswith("_1") else "Orientation_Table_Init : 0.0"
    content = {"Trajectoires_Moyennes": {
        entity: {"All data": {key: group(poses)}}
        for entity, poses in (("Table", table), ("Sujet 1", table + subject_offset * normal),
                              ("Sujet 2", table - subject_offset * normal))
    }}
    path = folder / f"{name}_mean.json"
    path.write_text(json.dumps(content))
    return path


def write_durations(folder: Path, durations: dict[str, float]) -> Path:
    """A `time_and_vel_sub1_2_leader.json` with one pair per trajectory duration."""
    content = {"pair_01": {name: {"Duration (s)": d, "Mean_velocity (m.s^-1)": 0.5}
                           for name, d in durations.items()}}
    path = folder / "time_and_vel_sub1_2_leader.json"
    path.write_text(json.dumps(content))
    return path


def straight_poses(start, goal, n: int = 500) -> np.ndarray:
    s = np.linspace(0.0, 1.0, n)
    profile = s * s * (3.0 - 2.0 * s)
    return np.asarray(start) + profile[:, None] * (np.asarray(goal) - np.asarray(start))


@pytest.fixture
def synthetic_folder(tmp_path: Path) -> Path:
    """A folder with one forward trajectory (3 m along x) and its duration."""
    write_mean_file(tmp_path, "d1_p4_gris_1", straight_poses([0, 0, 0], [3, 0, 0]))
    write_durations(tmp_path, {"d1_p4_gris_1": 8.0})
    return tmp_path


@pytest.fixture
def study_data(monkeypatch) -> Dataset:
    """The study's data as a user gets it with nothing set: the embedded copy."""
    monkeypatch.delenv(DATA_ENV_VAR, raising=False)
    return Dataset()


@pytest.fixture
def shared_folder() -> Path:
    """This workplace's copy of the dataset beside the repository (absent elsewhere)."""
    if not SHARED_FOLDER.is_dir():
        pytest.skip(f"no shared dataset at {SHARED_FOLDER}")
    return SHARED_FOLDER


def assert_drawn_figure(path: Path, min_side_px: int = 200) -> None:
    """`path` is a PNG of a real figure: big enough, and not one flat colour."""
    import matplotlib.image

    pixels = matplotlib.image.imread(path)
    assert min(pixels.shape[:2]) >= min_side_px, pixels.shape
    rgb = pixels[..., :3].reshape(-1, 3)
    assert len(np.unique(rgb, axis=0)) > 20  # lines, labels and axes, not a blank canvas


ARC_STEP_S = 0.02  # the sampling of `arc_pose`


def arc_pose(k: int) -> np.ndarray:
    """A table turning at 0.5 rad/s while moving at 0.6 m/s, sample k (every ARC_STEP_S)."""
    t = k * ARC_STEP_S
    return np.array([np.sin(0.5 * t) * 1.2, (1 - np.cos(0.5 * t)) * 1.2, 0.5 * t])


def synthetic_trajectory(n: int = 120, duration: float = 2.38) -> MeanTrajectory:
    """`n` samples of `arc_pose` as a mean trajectory, its subjects beside the table."""
    poses = np.array([arc_pose(k) for k in range(n)])
    return MeanTrajectory(name="d1_p4_gris_1", leader="all", orientation_group="0",
                          n_trials=1, table=poses, subject1=poses + [0, 0.9, 0],
                          subject2=poses - [0, 0.9, 0], duration_s=duration)


def interrupted_cli(args: list[str], log: Path, lines: int, timeout_s: float = 60) -> int:
    """Run `drake-carry ARGS` until its output file `log` holds `lines` lines, then press
    Ctrl-C (SIGINT); its exit status (130 when it stopped cleanly)."""
    # As from a terminal: a background job (e.g. CI under nohup) inherits SIGINT ignored.
    process = subprocess.Popen([sys.executable, "-m", "drake_carry.cli", *args],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and (not log.exists()
                                           or len(log.read_text().splitlines()) < lines):
        time.sleep(0.2)
    process.send_signal(signal.SIGINT)
    status = process.wait(timeout_s)
    assert status == 130, process.stderr.read()
    return status


def motion_of(X_WB, V_WB) -> tuple:
    """A body's pose and spatial velocity (Drake's) as `geometry.BodyMotion` arrays."""
    return (X_WB.rotation().matrix(), X_WB.translation(), V_WB.rotational(),
            V_WB.translational())
