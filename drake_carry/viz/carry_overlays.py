"""What a carry replay shows besides TALOS and the table, drawn after the run from logged
signals into the Meshcat recording: the human partner, the four hands' forces on the table,
the predicted table path and the planned footsteps, all under `PREFIX`."""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.geometry import (
    Box,
    Cylinder,
    Meshcat,
    MeshcatAnimation,
    Rgba,
    Sphere,
    SurfaceTriangle,
    TriangleSurfaceMesh,
)
from pydrake.math import RigidTransform, RotationMatrix

from drake_carry.viz.replay import FRAMES_PER_SECOND

PREFIX = "/carry"
FORCE_SCALE_M_PER_N = 0.01  # arrow length per newton of force
MIN_FORCE_N = 1.0  # smaller forces hide their arrow
SNAPSHOT_PERIOD_S = 0.5  # at most one prediction / footstep snapshot drawn per this time
BEHIND_M = 0.3  # the human stands this far behind its hands' midpoint
SHAFT_RADIUS_M, TIP_RADIUS_M, TIP_LENGTH_M = 0.012, 0.03, 0.06
FOOTSTEP_SIZE_M = (0.2, 0.1, 0.005)
HUMAN_RGBA = Rgba(0.55, 0.58, 0.65, 1.0)
ROBOT_FORCE_RGBA = Rgba(0.9, 0.45, 0.1, 1.0)
HUMAN_FORCE_RGBA = Rgba(0.15, 0.4, 0.9, 1.0)
PREDICTION_RGBA = Rgba(0.55, 0.1, 0.65, 1.0)
FOOTSTEP_RGBA = Rgba(0.15, 0.45, 0.25, 0.8)
Snapshots = list[tuple[float, np.ndarray]]


@dataclasses.dataclass(frozen=True)
class CarryOverlay:
    """The logged signals a carry replay's overlays are drawn from (world frame)."""

    t: np.ndarray  # (n,) s, the log times
    human_hands: np.ndarray  # (6, n) m, the human's left then right hand on the table
    human_forces: np.ndarray  # (6, n) N, force each human hand applies to the table
    robot_hands: np.ndarray  # (6, n) m, TALOS's two grasp points on the table
    robot_forces: np.ndarray  # (6, n) N, force each TALOS hand applies to the table
    predictions: Snapshots  # (time s, (k, 3) predicted table x, y, theta), sorted by time
    footsteps: Snapshots  # (time s, (m, 3) planned footsteps x, y, yaw), sorted by time
    path_height_m: float = 0.9  # height at which the predicted table path is drawn

    def __post_init__(self) -> None:
        if np.ndim(self.t) != 1 or len(self.t) == 0:
            raise ValueError(f"t must be a non-empty 1-D array, got shape {np.shape(self.t)}")
        n = len(self.t)
        for name in ("human_hands", "human_forces", "robot_hands", "robot_forces"):
            if np.shape(getattr(self, name)) != (6, n):
                raise ValueError(f"{name} must have shape (6, {n}) like t, "
                                 f"got {np.shape(getattr(self, name))}")
        for name in ("predictions", "footsteps"):
            times = [time for time, _ in getattr(self, name)]
            if np.any(np.diff(times) < 0):
                raise ValueError(f"{name} must be sorted by time")
            for time, rows in getattr(self, name):
                if np.ndim(rows) != 2 or np.shape(rows)[1] != 3:
                    raise ValueError(f"{name} at {time} s must be (k, 3), got {np.shape(rows)}")


def draw_carry_overlays(meshcat: Meshcat, overlay: CarryOverlay) -> None:
    """Add the overlays to `meshcat`'s scene and to its recording (call while recording,
    before `replay.write_replay`), one animation frame per 1/FRAMES_PER_SECOND s of `t`
    showing the first log sample at or after its time:

    - the human, a grey figure standing BEHIND_M behind its hands' midpoint (away from the
      robot's hands), facing the table;
    - an arrow from each hand along its force, FORCE_SCALE_M_PER_N m/N long (0.01 m/N),
      hidden under MIN_FORCE_N; TALOS's orange, the human's blue;
    - the predicted table path (purple line at `path_height_m`) and the planned footsteps
      (flat boxes on the floor) of one snapshot every SNAPSHOT_PERIOD_S, each shown from its
      time until the next drawn snapshot's."""
    animation = meshcat.get_mutable_recording()
    first, last = (_frame(time) for time in (overlay.t[0], overlay.t[-1]))
    frames = np.arange(first, last + 1)
    index = np.minimum(np.searchsorted(overlay.t, frames / FRAMES_PER_SECOND), len(overlay.t) - 1)
    _draw_human(meshcat, animation, frames, overlay.human_hands[:, index],
                overlay.robot_hands[:, index])
    for who, hands, forces, rgba in (("robot", overlay.robot_hands, overlay.robot_forces,
                                      ROBOT_FORCE_RGBA),
                                     ("human", overlay.human_hands, overlay.human_forces,
                                      HUMAN_FORCE_RGBA)):
        for side, rows in (("left", slice(0, 3)), ("right", slice(3, 6))):
            _draw_arrow(meshcat, animation, f"{PREFIX}/forces/{who}_{side}", rgba, frames,
                        hands[rows, index].T, forces[rows, index].T)
    predictions = _every(overlay.predictions, SNAPSHOT_PERIOD_S)
    for path, (_, poses) in zip(_shown_in_turn(animation, "predictions", predictions),
                                predictions):
        if len(poses):
            line = np.vstack([*poses[:, :2].T, np.full(len(poses), overlay.path_height_m)])
            meshcat.SetLine(path, line, 3.0, PREDICTION_RGBA)
    steps = _every(overlay.footsteps, SNAPSHOT_PERIOD_S)
    for path, (_, poses) in zip(_shown_in_turn(animation, "footsteps", steps), steps):
        if len(poses):
            meshcat.SetObject(path, _footstep_boxes(poses), FOOTSTEP_RGBA)


def _frame(time_s: float) -> int:
    """The animation frame showing time `time_s` (s)."""
    return int(round(time_s * FRAMES_PER_SECOND))


def _every(snapshots: Snapshots, period_s: float) -> Snapshots:
    """The first snapshot and then each one at least `period_s` after the last one kept."""
    kept: Snapshots = []
    for snapshot in snapshots:
        if not kept or snapshot[0] >= kept[-1][0] + period_s:
            kept.append(snapshot)
    return kept


def _shown_in_turn(animation: MeshcatAnimation, group: str, snapshots: Snapshots) -> list[str]:
    """One path per snapshot under PREFIX/`group`, each visible in the recording from its
    snapshot's time until the next one's."""
    paths = [f"{PREFIX}/{group}/{i:03d}" for i in range(len(snapshots))]
    starts = [_frame(time) for time, _ in snapshots]
    for path, start, end in zip(paths, starts, [*starts[1:], None]):
        if start > 0:
            animation.SetProperty(0, path, "visible", False)
        animation.SetProperty(start, path, "visible", True)
        if end is not None:
            animation.SetProperty(end, path, "visible", False)
    return paths


def _draw_human(meshcat: Meshcat, animation: MeshcatAnimation, frames: np.ndarray,
                human_hands: np.ndarray, robot_hands: np.ndarray) -> None:
    """The human figure (x toward the table, origin on the floor), moved each frame to
    BEHIND_M behind the midpoint of `human_hands` (6, frames), facing away from the midpoint
    of `robot_hands`; its arms reach its hands' median place in its own frame."""
    human_mid = (human_hands[0:2] + human_hands[3:5]).T / 2
    behind = human_mid - (robot_hands[0:2] + robot_hands[3:5]).T / 2
    behind /= np.maximum(np.linalg.norm(behind, axis=1, keepdims=True), 1e-9)
    poses = [RigidTransform(RotationMatrix.MakeZRotation(np.arctan2(-b[1], -b[0])),
                            [*(mid + BEHIND_M * b), 0.0]) for mid, b in zip(human_mid, behind)]
    path = f"{PREFIX}/human"
    for frame, X_WH in zip(frames, poses):
        animation.SetTransform(int(frame), path, X_WH)
    parts = {"torso": (Box(0.25, 0.45, 0.6), [0, 0, 1.15]), "head": (Sphere(0.11), [0, 0, 1.65]),
             "left_leg": (Cylinder(0.07, 0.85), [0, 0.11, 0.425]),
             "right_leg": (Cylinder(0.07, 0.85), [0, -0.11, 0.425])}
    for name, (shape, position) in parts.items():
        meshcat.SetObject(f"{path}/{name}", shape, HUMAN_RGBA)
        meshcat.SetTransform(f"{path}/{name}", RigidTransform(position))
    for name, shoulder, rows in (("left_arm", [0, 0.27, 1.4], slice(0, 3)),
                                 ("right_arm", [0, -0.27, 1.4], slice(3, 6))):
        hand = np.median([X_WH.inverse() @ p for X_WH, p in zip(poses, human_hands[rows].T)],
                         axis=0)
        reach = hand - shoulder
        meshcat.SetObject(f"{path}/{name}", Cylinder(0.04, np.linalg.norm(reach)), HUMAN_RGBA)
        meshcat.SetTransform(f"{path}/{name}", RigidTransform(
            RotationMatrix.MakeFromOneVector(reach, 2), (hand + shoulder) / 2))


def _draw_arrow(meshcat: Meshcat, animation: MeshcatAnimation, path: str, rgba: Rgba,
                frames: np.ndarray, points: np.ndarray, forces: np.ndarray) -> None:
    """A unit arrow along +z at `path` (a shaft scaled along z, a cone tip moved to the
    shaft's end), placed each frame at `points` (frames, 3) along `forces` (frames, 3) N,
    FORCE_SCALE_M_PER_N long; visible only while the force reaches MIN_FORCE_N."""
    meshcat.SetObject(f"{path}/shaft/body", Cylinder(SHAFT_RADIUS_M, 1.0), rgba)
    meshcat.SetTransform(f"{path}/shaft/body", RigidTransform([0, 0, 0.5]))
    meshcat.SetObject(f"{path}/tip/cone", _cone(TIP_RADIUS_M, TIP_LENGTH_M), rgba)
    magnitudes = np.linalg.norm(forces, axis=1)
    visible = magnitudes >= MIN_FORCE_N
    for k, frame in enumerate(int(f) for f in frames):
        if k == 0 or visible[k] != visible[k - 1]:
            animation.SetProperty(frame, path, "visible", bool(visible[k]))
        if visible[k]:
            shaft = max(FORCE_SCALE_M_PER_N * magnitudes[k] - TIP_LENGTH_M, 1e-3)
            animation.SetTransform(frame, path, RigidTransform(
                RotationMatrix.MakeFromOneVector(forces[k], 2), points[k]))
            animation.SetProperty(frame, f"{path}/shaft", "scale", [1.0, 1.0, shaft])
            animation.SetProperty(frame, f"{path}/tip", "position", [0.0, 0.0, shaft])


def _cone(radius_m: float, length_m: float, sides: int = 12) -> TriangleSurfaceMesh:
    """A cone, its base (radius `radius_m`) on z = 0 and its apex at z = `length_m`."""
    angles = np.linspace(0, 2 * np.pi, sides, endpoint=False)
    ring = [np.array([radius_m * np.cos(a), radius_m * np.sin(a), 0.0]) for a in angles]
    vertices = [*ring, np.array([0, 0, length_m]), np.zeros(3)]
    apex, center = sides, sides + 1
    triangles = [triangle for i in range(sides) for triangle in (
        SurfaceTriangle(i, (i + 1) % sides, apex), SurfaceTriangle(center, (i + 1) % sides, i))]
    return TriangleSurfaceMesh(triangles, vertices)


# The 12 triangles of a box whose corner (i, j, k) in {0, 1}^3 (x, y, z) has index 4i + 2j + k.
BOX_TRIANGLES = ((0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1), (2, 3, 7),
                 (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3))


def _footstep_boxes(poses: np.ndarray) -> TriangleSurfaceMesh:
    """One mesh of FOOTSTEP_SIZE_M boxes lying on the floor, one per footstep (x m, y m, yaw
    rad) row of `poses` (one object per snapshot keeps the HTML small)."""
    length, width, height = FOOTSTEP_SIZE_M
    corners = np.array([[x, y, z] for x in (-length / 2, length / 2)
                        for y in (-width / 2, width / 2) for z in (0.0, height)])
    vertices, triangles = [], []
    for x, y, yaw in poses:
        offset = len(vertices)
        rotation = RotationMatrix.MakeZRotation(yaw).matrix()
        vertices += list(corners @ rotation.T + [x, y, 0.0])
        triangles += [SurfaceTriangle(*(offset + v for v in corner)) for corner in BOX_TRIANGLES]
    return TriangleSurfaceMesh(triangles, vertices)
