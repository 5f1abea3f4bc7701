"""Meshcat recording -> one self-contained HTML replay (opens with no server)."""

import os

import numpy as np
from pydrake.geometry import Meshcat, MeshcatVisualizer, MeshcatVisualizerParams, Role, SceneGraph
from pydrake.systems.framework import DiagramBuilder

from drake_carry.files import atomic_write

FRAMES_PER_SECOND = 30.0


def side_view(start_xy, end_xy) -> tuple[np.ndarray, np.ndarray]:
    """Camera position and target (world) looking at the stretch from `start_xy` to
    `end_xy` from its right-hand side, slightly ahead and above, all of it in view."""
    start, end = np.asarray(start_xy, float), np.asarray(end_xy, float)
    span = max(float(np.linalg.norm(end - start)), 1.0)
    along = (end - start) / span if np.linalg.norm(end - start) > 1e-6 else np.array([1.0, 0.0])
    right = np.array([along[1], -along[0]])
    target = np.array([*(start + end) / 2, 0.6])
    offset = (1.2 * span + 1.0) * right + 0.3 * span * along
    return target + [offset[0], offset[1], 0.5 + 0.3 * span], target


def add_recorder(builder: DiagramBuilder, scene_graph: SceneGraph) -> Meshcat:
    """A Meshcat (own local server) drawing the illustration geometry; call `start` before
    simulating."""
    meshcat = Meshcat()
    params = MeshcatVisualizerParams(role=Role.kIllustration,
                                     publish_period=1.0 / FRAMES_PER_SECOND)
    MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat, params)
    return meshcat


def start(meshcat: Meshcat) -> None:
    """Record animation frames instead of drawing them live."""
    meshcat.StartRecording(frames_per_second=FRAMES_PER_SECOND,
                           set_visualizations_while_recording=False)


def write_replay(
    meshcat: Meshcat, path: str | os.PathLike, camera_in_world: np.ndarray,
    target_in_world: np.ndarray
) -> int:
    """Stop recording, frame the camera, write the static HTML atomically; returns its size in
    bytes."""
    meshcat.StopRecording()
    meshcat.PublishRecording()
    meshcat.SetCameraPose(np.asarray(camera_in_world, float), np.asarray(target_in_world, float))
    html = meshcat.StaticHtml()
    with atomic_write(path) as stream:
        stream.write(html)
    return len(html.encode())
