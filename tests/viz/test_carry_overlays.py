import base64
import dataclasses
import re

import numpy as np
import pytest
import umsgpack  # meshcat's own msgpack: Meshcat's static HTML carries msgpack commands
from pydrake.geometry import Meshcat

from drake_carry.viz import replay
from drake_carry.viz.carry_overlays import CarryOverlay, draw_carry_overlays

SPEED_M_S = 0.3  # the synthetic hands' walk along +x


def synthetic_overlay(duration_s: float, snapshot_times=(0.0, 1.5, 3.0)) -> CarryOverlay:
    """Hands moving along +x at SPEED_M_S, the human's 2 m ahead of the robot's; constant
    forces but the human's right hand letting go at 2.5 s; one prediction and one
    footstep plan per `snapshot_times`."""
    t = np.arange(0.0, duration_s, 1e-3)
    x = SPEED_M_S * t

    def hands(x0: float) -> np.ndarray:
        return np.vstack([x + x0, np.full_like(t, 0.3), np.full_like(t, 0.75),
                          x + x0, np.full_like(t, -0.3), np.full_like(t, 0.75)])

    robot_forces = np.tile([[5.0], [0.0], [50.0]], (2, len(t)))
    human_forces = np.tile([[-5.0], [0.0], [50.0]], (2, len(t)))
    human_forces[3:, t >= 2.5] = 0.0
    line = np.column_stack([np.linspace(0, 1, 20), np.zeros(20), np.zeros(20)])
    steps = np.column_stack([np.arange(12) * 0.15, 0.1 * (-1) ** np.arange(12), np.zeros(12)])
    return CarryOverlay(t, hands(2.0), human_forces, hands(0.0), robot_forces,
                        [(s, line + [SPEED_M_S * s, 0, 0]) for s in snapshot_times],
                        [(s + 0.2, steps + [SPEED_M_S * s, 0, 0]) for s in snapshot_times])


def replay_html(overlay: CarryOverlay | None) -> str:
    """The static HTML of a bare Meshcat recording with `overlay` drawn (None: nothing)."""
    meshcat = Meshcat()
    replay.start(meshcat)
    if overlay is not None:
        draw_carry_overlays(meshcat, overlay)
    meshcat.StopRecording()
    meshcat.PublishRecording()
    return meshcat.StaticHtml()


def commands(html: str) -> list[dict]:
    """The Meshcat commands the static HTML replays (base64 msgpack data URIs)."""
    blobs = re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)", html)
    return [umsgpack.unpackb(base64.b64decode(blob)) for blob in blobs]


def tracks(html: str) -> dict[tuple[str, str], dict[int, object]]:
    """(path, property) -> {frame: value} of the HTML's animation."""
    (animation,) = [c for c in commands(html) if c["type"] == "set_animation"]
    return {(a["path"], track["name"].lstrip(".")): {k["time"]: k["value"] for k in track["keys"]}
            for a in animation["animations"] for track in a["clip"]["tracks"]}


@pytest.fixture(scope="module")
def html() -> str:
    return replay_html(synthetic_overlay(5.0))


def test_every_overlay_object_is_in_the_html(html):
    objects = {c["path"] for c in commands(html) if c["type"] == "set_object"}
    arrows = [f"/carry/forces/{who}_{side}" for who in ("robot", "human")
              for side in ("left", "right")]
    assert {f"/carry/human/{part}" for part in ("torso", "head", "left_leg", "right_leg",
                                                 "left_arm", "right_arm")} <= objects
    assert {f"{arrow}/{part}" for arrow in arrows for part in ("shaft/body", "tip/cone")
            } <= objects
    assert {f"/carry/{group}/{i:03d}" for group in ("predictions", "footsteps")
            for i in range(3)} <= objects


def test_the_human_walks_with_its_hands_behind_them_facing_the_table(html):
    position = tracks(html)[("/carry/human", "position")]
    assert sorted(position) == list(range(151))  # a key per frame of 0 to 4.999 s at 30 fps
    # behind its hands' midpoint (x = 2 m + walk), away from the robot's hands (at lower x)
    assert position[0] == pytest.approx([2.3, 0.0, 0.0])
    assert position[60][0] - position[0][0] == pytest.approx(SPEED_M_S * 2.0, abs=1e-3)
    x, y, z, w = tracks(html)[("/carry/human", "quaternion")][30]  # three.js order
    assert (x, y) == pytest.approx((0.0, 0.0))
    assert np.cos(2 * np.arctan2(z, w)) == pytest.approx(-1.0)  # yaw pi: facing the table


def test_arrows_follow_their_force_and_a_zero_force_hides_its_arrow(html):
    animation = tracks(html)
    assert animation[("/carry/forces/robot_left/tip", "position")][0][2] == pytest.approx(
        0.01 * np.hypot(5.0, 50.0) - 0.06)  # 0.01 m/N less the tip
    assert animation[("/carry/forces/human_left", "visible")] == {0: True}
    assert animation[("/carry/forces/human_right", "visible")] == {0: True, 75: False}
    assert max(animation[("/carry/forces/human_right", "position")]) == 74


def test_each_snapshot_is_visible_until_the_next_one(html):
    animation = tracks(html)
    assert animation[("/carry/predictions/000", "visible")] == {0: True, 45: False}
    assert animation[("/carry/predictions/001", "visible")] == {0: False, 45: True, 90: False}
    assert animation[("/carry/predictions/002", "visible")] == {0: False, 90: True}
    assert animation[("/carry/footsteps/001", "visible")] == {0: False, 51: True, 96: False}


def test_snapshots_are_drawn_at_most_two_per_second():
    overlay = synthetic_overlay(2.0, snapshot_times=(0.0, 0.2, 0.4, 0.6, 0.8))
    objects = {c["path"] for c in commands(replay_html(overlay)) if c["type"] == "set_object"}
    assert {p for p in objects if p.startswith("/carry/predictions/")} == {
        "/carry/predictions/000", "/carry/predictions/001"}  # 0.0 and 0.6 s


def test_a_20_second_carry_adds_well_under_3_mb():
    overlay = synthetic_overlay(20.0, snapshot_times=np.arange(0.0, 20.0, 0.1))
    forces = overlay.robot_forces + 20 * np.sin(overlay.t)  # changing every frame
    added = len(replay_html(dataclasses.replace(overlay, robot_forces=forces))) - len(
        replay_html(None))
    assert added < 1.5e6, added


@pytest.mark.parametrize("field, value", [
    ("human_hands", np.zeros((3, 10))), ("robot_forces", np.zeros((6, 9))),
    ("t", np.zeros((1, 10))), ("predictions", [(0.0, np.zeros((5, 2)))]),
    ("footsteps", [(1.0, np.zeros((2, 3))), (0.0, np.zeros((2, 3)))]),
])
def test_bad_shapes_name_the_argument(field, value):
    good = dict(t=np.arange(10) * 1e-3, human_hands=np.zeros((6, 10)),
                human_forces=np.zeros((6, 10)), robot_hands=np.zeros((6, 10)),
                robot_forces=np.zeros((6, 10)), predictions=[], footsteps=[])
    with pytest.raises(ValueError, match=f"^{field} "):
        CarryOverlay(**{**good, field: value})
