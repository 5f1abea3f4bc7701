"""Loading the human-human table-carriage dataset (mean trajectories).

The layout is the public dataset's `src/Data/Human` (see the dataset README):
`<goal>_<1|2>_mean.json` files of time-normalised mean paths, plus
`time_and_vel_*.json` trial durations. Any subset of the trajectory files is valid.

Where the data comes from: `--data DIR` (a folder in that layout), else
`$DRAKE_CARRY_DATA`, else the compact copy embedded in the package
(`resources/carriage/carriage.zip`, the same layout in one archive; rebuilt by
`scripts/pack_dataset.py`). Messages name the data by its `label`: `embedded`, or the
folder as it was given.
"""

from __future__ import annotations

import io
import json
import os
import re
import zipfile
from dataclasses import dataclass
from functools import cached_property
from importlib import resources
from importlib.resources.abc import Traversable
from pathlib import Path

import numpy as np
import pandas as pd

from drake_carry.errors import BadInput

N_SAMPLES = 500
DATA_ENV_VAR = "DRAKE_CARRY_DATA"
MEAN_FILE_PATTERN = re.compile(r"^(?P<goal>d\d_p\d_[a-z]+)_(?P<path>[12])_mean\.json$")
ENTITIES = {"Table": "table", "Sujet 1": "subject1", "Sujet 2": "subject2"}
LEADERS = {"All data": "all", "Sujet 1": "subject1", "Sujet 2": "subject2", "Sujet 1 et 2": "both"}
DURATION_FILES = {
    "time_and_vel_sub1_leader.json": "subject1",
    "time_and_vel_sub2_leader.json": "subject2",
    "time_and_vel_sub1_2_leader.json": "both",
}
FRAME_COLUMNS = [
    "trajectory", "goal", "direction", "entity", "leader", "orientation_group",
    "n_trials", "sample", "t", "x", "y", "theta",
]


EMBEDDED = "embedded"
EMBEDDED_ARCHIVE = ("carriage", "carriage.zip")  # under drake_carry/resources


@dataclass(frozen=True)
class DataSource:
    """Where the dataset's files are read: a folder, or the embedded archive's root."""

    root: Traversable
    label: str  # `embedded`, or the folder as the user gave it

    @classmethod
    def embedded(cls) -> "DataSource":
        archive = resources.files("drake_carry.resources").joinpath(*EMBEDDED_ARCHIVE)
        return cls(zipfile.Path(zipfile.ZipFile(archive.open("rb"))), EMBEDDED)

    @classmethod
    def folder(cls, folder: str | os.PathLike) -> "DataSource":
        if not Path(folder).is_dir():
            raise BadInput(f"data folder {folder} does not exist")
        return cls(Path(folder), str(folder))

    @classmethod
    def resolve(cls, folder: str | os.PathLike | None = None) -> "DataSource":
        """`folder`, else `$DRAKE_CARRY_DATA`, else the embedded copy."""
        if folder is None:
            folder = os.environ.get(DATA_ENV_VAR) or None
        return cls.embedded() if folder is None else cls.folder(folder)

    def names(self) -> list[str]:
        return sorted(entry.name for entry in self.root.iterdir())

    def exists(self, name: str) -> bool:
        return self.root.joinpath(name).is_file()

    def where(self, name: str) -> str:
        """How messages name one file of the data."""
        return f"{self.label}/{name}"

    def read_text(self, name: str) -> str:
        try:
            return self.root.joinpath(name).read_text()
        except (OSError, KeyError) as error:
            raise BadInput(f"{self.where(name)}: cannot read ({error})") from None


@dataclass(frozen=True)
class MeanTrajectory:
    """One time-normalised mean trajectory of the table and both subjects.

    Poses are (N, 3) arrays of (x, y, theta) in the global frame; theta is unwrapped.
    """

    name: str
    leader: str
    orientation_group: str
    n_trials: int
    table: np.ndarray
    subject1: np.ndarray
    subject2: np.ndarray
    duration_s: float

    @property
    def goal(self) -> str:
        return self.name.rsplit("_", 1)[0]

    @property
    def direction(self) -> str:
        return "forward" if self.name.endswith("_1") else "return"

    @property
    def t(self) -> np.ndarray:
        """The real time axis of the samples, from the humans' mean duration."""
        return np.linspace(0.0, self.duration_s, len(self.table))

    @property
    def dt(self) -> float:
        return self.duration_s / (len(self.table) - 1)


def _read_json(source: DataSource, name: str) -> dict:
    path = source.where(name)
    try:
        content = json.loads(source.read_text(name))
    except json.JSONDecodeError as error:
        raise BadInput(f"{path}: malformed JSON ({error.msg} at line {error.lineno})") from None
    if not isinstance(content, dict):
        raise BadInput(f"{path}: expected a JSON object at the top level")
    return content


def _field(mapping: dict, key: str, path: str, where: str):
    if not isinstance(mapping, dict) or key not in mapping:
        raise BadInput(f"{path}: missing field '{key}' in {where or 'the top level'}")
    return mapping[key]


def _samples(group: dict, key: str, path: str, where: str) -> np.ndarray:
    values = _field(group, key, path, where)
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise BadInput(f"{path}: field '{key}' in {where} is not a list of numbers") from None
    if array.ndim != 1 or len(array) < 2 or not np.all(np.isfinite(array)):
        raise BadInput(f"{path}: field '{key}' in {where} must be a list of finite numbers")
    return array


def _poses(group: dict, path: str, where: str) -> np.ndarray:
    x = _samples(group, "x", path, where)
    y = _samples(group, "y", path, where)
    theta = _samples(group, "Orientation_Globale", path, where)
    if not len(x) == len(y) == len(theta):
        raise BadInput(f"{path}: x, y and Orientation_Globale differ in length in {where}")
    return np.column_stack([x, y, np.unwrap(theta)])


def read_durations(source: DataSource) -> pd.DataFrame:
    """Per-trial durations and speeds: columns trajectory, leader, pair, duration_s, speed_mps."""
    rows = []
    for filename, leader in DURATION_FILES.items():
        if not source.exists(filename):
            continue
        path = source.where(filename)
        for pair, trials in _read_json(source, filename).items():
            if not isinstance(trials, dict):
                raise BadInput(f"{path}: entry '{pair}' is not an object")
            for trajectory, record in trials.items():
                where = f"'{pair}/{trajectory}'"
                duration = _field(record, "Duration (s)", path, where)
                speed = _field(record, "Mean_velocity (m.s^-1)", path, where)
                if not all(isinstance(v, (int, float)) for v in (duration, speed)) or duration <= 0:
                    raise BadInput(f"{path}: non-numeric or non-positive duration/speed in {where}")
                rows.append((trajectory, leader, pair, float(duration), float(speed)))
    return pd.DataFrame(rows, columns=["trajectory", "leader", "pair", "duration_s", "speed_mps"])


class Dataset:
    """The mean trajectories of one data source (see the module docstring).

    `frame` is the tidy table of every entity, leader group and orientation group;
    `trajectories()` the representative mean of each trajectory (the group averaging
    the most trials).
    """

    def __init__(self, folder: str | os.PathLike | None = None) -> None:
        """`folder` in the public layout, else `$DRAKE_CARRY_DATA`, else the embedded copy."""
        self.source = DataSource.resolve(folder)
        self.files = [n for n in self.source.names() if MEAN_FILE_PATTERN.match(n)]
        if not self.files:
            raise BadInput(f"data folder {self.label} holds no trajectory files "
                           "(<goal>_<1|2>_mean.json)")

    @property
    def label(self) -> str:
        """`embedded`, or the folder as it was given."""
        return self.source.label

    def __reduce__(self):
        """Pickled as where it reads from (a sweep's worker processes open their own)."""
        return Dataset, (None if self.label == EMBEDDED else self.label,)

    @cached_property
    def durations(self) -> pd.DataFrame:
        return read_durations(self.source)

    def mean_duration(self, trajectory: str, leader: str = "all") -> float:
        """The humans' mean duration of a trajectory (s), for one leader group or all."""
        table = self.durations
        rows = table[table.trajectory == trajectory]
        if leader != "all":
            rows = rows[rows.leader == leader]
        if rows.empty:
            raise BadInput(
                f"{self.label}: no duration for '{trajectory}' (leader {leader}) "
                "in time_and_vel_*.json"
            )
        return float(rows.duration_s.mean())

    @cached_property
    def _groups(self) -> list[dict]:
        groups = []
        for filename in self.files:
            name = filename.removesuffix("_mean.json")
            path = self.source.where(filename)
            root = _field(_read_json(self.source, filename), "Trajectoires_Moyennes", path, "")
            for entity_key in ENTITIES:
                leaders = _field(root, entity_key, path, "'Trajectoires_Moyennes'")
                for leader_key, orientations in leaders.items():
                    if leader_key not in LEADERS:
                        raise BadInput(f"{path}: unknown leader group '{leader_key}'")
                    for orientation_key, group in orientations.items():
                        where = f"'{entity_key}/{leader_key}/{orientation_key}'"
                        n_trials = _field(group, "nb", path, where)
                        if not isinstance(n_trials, int) or n_trials < 0:
                            raise BadInput(f"{path}: field 'nb' in {where} is not a count")
                        groups.append(dict(
                            trajectory=name, entity=ENTITIES[entity_key],
                            leader=LEADERS[leader_key], orientation_group=orientation_key,
                            n_trials=n_trials, poses=_poses(group, path, where), path=path,
                        ))
        return groups

    @cached_property
    def frame(self) -> pd.DataFrame:
        """Tidy samples of every group, columns `FRAME_COLUMNS`."""
        parts = []
        for g in self._groups:
            n = len(g["poses"])
            duration = self._duration_or_nan(g["trajectory"], g["leader"])
            parts.append(pd.DataFrame({
                "trajectory": g["trajectory"],
                "goal": g["trajectory"].rsplit("_", 1)[0],
                "direction": "forward" if g["trajectory"].endswith("_1") else "return",
                "entity": g["entity"], "leader": g["leader"],
                "orientation_group": g["orientation_group"], "n_trials": g["n_trials"],
                "sample": np.arange(n), "t": np.linspace(0.0, duration, n),
                "x": g["poses"][:, 0], "y": g["poses"][:, 1], "theta": g["poses"][:, 2],
            }))
        return pd.concat(parts, ignore_index=True)[FRAME_COLUMNS]

    def _duration_or_nan(self, trajectory: str, leader: str) -> float:
        try:
            return self.mean_duration(trajectory, leader)
        except BadInput:
            return float("nan")

    def names(self) -> list[str]:
        """Trajectory names present, sorted."""
        return sorted({g["trajectory"] for g in self._groups})

    def trajectory(self, name: str, leader: str = "all", orientation_group: str | None = None
                   ) -> MeanTrajectory:
        """One mean trajectory; by default the group averaging the most trials."""
        candidates = [g for g in self._groups if g["trajectory"] == name
                      and g["entity"] == "table" and g["leader"] == leader
                      and orientation_group in (None, g["orientation_group"])]
        if not candidates:
            raise BadInput(
                f"no trajectory '{name}' (leader {leader}, orientation {orientation_group}) "
                f"in {self.label} data; available: {', '.join(self.names())}"
            )
        table = max(candidates, key=lambda g: g["n_trials"])

        def entity(key: str) -> np.ndarray:
            for g in self._groups:
                if (g["trajectory"], g["entity"], g["leader"], g["orientation_group"]) == (
                        name, key, leader, table["orientation_group"]):
                    return g["poses"]
            raise BadInput(f"{table['path']}: no '{key}' entry for the group of the table")

        return MeanTrajectory(
            name=name, leader=leader, orientation_group=table["orientation_group"],
            n_trials=table["n_trials"], table=table["poses"], subject1=entity("subject1"),
            subject2=entity("subject2"), duration_s=self.mean_duration(name, leader),
        )

    def trajectories(self) -> list[MeanTrajectory]:
        """The representative mean trajectory of every trajectory in the data."""
        return [self.trajectory(name) for name in self.names()]

    def subject_offsets(self) -> dict[str, np.ndarray]:
        """Each subject's pose in the table frame over normalised time.

        Returns {"subject1_forward": (500, 3), "subject1_return": ..., "subject2_...": ...}.
        """
        offsets = {}
        for subject in ("subject1", "subject2"):
            name = f"{subject}_wrt_table.dat"
            try:
                rows = np.loadtxt(io.StringIO(self.source.read_text(name)))
            except ValueError as error:
                raise BadInput(f"{self.source.where(name)}: cannot read ({error})") from None
            if rows.ndim != 2 or rows.shape[0] != 6 or not np.all(np.isfinite(rows)):
                raise BadInput(f"{self.source.where(name)}: expected 6 rows of finite numbers, "
                               f"got shape {rows.shape}")
            offsets[f"{subject}_forward"] = rows[[0, 2, 4]].T
            offsets[f"{subject}_return"] = rows[[1, 3, 5]].T
        return offsets


