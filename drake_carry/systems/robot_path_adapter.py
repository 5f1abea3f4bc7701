"""`RobotPathAdapter`: the robot's reference path from the (predicted) table path.

The paper's coupling: the table path is moved by the robot's offset in the table
frame (to the free side of the table) and travelled at the measured table speed.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from drake_carry.geometry import wrap_angle
from drake_carry.walking.reference_paths import (
    ReferencePath,
    led_poses,
    offset_poses,
    retime_at_speed,
    sampled_path,
    turned_about,
    turned_toward_travel,
)

_STILL_MPS = 1e-3
BLEND_SAMPLES = 41  # of the reference while it blends from following to holding


def _mean_speed(times: np.ndarray, poses: np.ndarray) -> float:
    """The (x, y) path's length over its duration (m/s)."""
    return float(np.linalg.norm(np.diff(poses[:, :2], axis=0), axis=1).sum()
                 / (times[-1] - times[0]))


class RobotPathAdapter(LeafSystem):
    """Input `table_path` (a ReferencePath of table poses over time), optional
    `table_speed` (1: m/s) and optional `lead_velocity` (3: the table's vx, vy in m/s
    and omega in rad/s, world); output `reference_path` (the robot's ReferencePath).

    `offset` = (forward, left, yaw) of the robot's reference frame in the table frame,
    e.g. (-0.9, 0, 0) behind a table whose frame faces the walking direction. With
    `table_speed` connected, the moved path from now on is re-timed to that speed
    (below 1 mm/s the robot holds its current pose); unconnected, it keeps the table
    path's timing. With `lead_velocity` connected, the table path's poses from now on
    move ahead by that twist times the time from now, before the offset (e.g.
    `ForceAdmittance`): a lead turn rate turns the robot about the table's centre, and
    at `full_lead_turn_rad_s` it replaces the path's own turn (`led_poses`). With `hold`
    (1: 0..1) connected, the reference blends pose by pose from following the path (0)
    to holding the current pose on it, moved by the lead twist only (1) (e.g. while a
    supervisor lets the partner settle the table).

    With `max_heading_ahead_rad` > 0 the led reference's heading now continues the
    heading the last reference (remembered every `period_s`) asked for now, as far as it
    was ahead in the lead turn's sense and at most that limit times the lead's share of
    `full_lead_turn_rad_s`: the turn a lead asks for and the robot has not made yet is
    kept (an admittance integrates its lead) instead of restarting from the measured
    heading at every update, which lost most of it to the walk's lag; none is kept once
    the lead stops turning or turns back. The led table turns about `pivot` (m, table
    frame: where the lead's turn is about).
    """

    def __init__(self, offset: tuple[float, float, float], turn_radius_m: float = 0.5,
                 turn_to_travel_rad: float = 0.0, full_lead_turn_rad_s: float = math.inf,
                 max_speed_mps: float = math.inf, max_heading_ahead_rad: float = 0.0,
                 pivot: tuple[float, float] = (0.0, 0.0), period_s: float = 0.1,
                 lead_ahead_s: float = 0.0):
        """`turn_to_travel_rad` > 0 turns the robot's heading toward its direction of
        travel by up to that much (see `turned_toward_travel`); a lead turning the table
        at `full_lead_turn_rad_s` overrides the table path's own turn (see `led_poses`);
        the reference never travels faster than `max_speed_mps` (its mean speed over the
        path, re-timed to that speed when the path asks for more); the lead twist moves the
        path's poses by itself times their time from `lead_ahead_s` before now."""
        super().__init__()
        if not max_speed_mps > 0:
            raise ValueError(f"max_speed_mps must be > 0, got {max_speed_mps}")
        self._max_speed = float(max_speed_mps)
        if not (max_heading_ahead_rad >= 0 and period_s > 0):
            raise ValueError(f"max_heading_ahead_rad must be >= 0 and period_s > 0, got "
                             f"{max_heading_ahead_rad} and {period_s}")
        self._max_ahead = float(max_heading_ahead_rad)
        if not lead_ahead_s >= 0:
            raise ValueError(f"lead_ahead_s must be >= 0, got {lead_ahead_s}")
        self._lead_ahead = float(lead_ahead_s)
        self._pivot = tuple(float(v) for v in pivot)
        self._full_lead_turn = float(full_lead_turn_rad_s)
        self._turn_to_travel = float(turn_to_travel_rad)
        if len(offset) != 3 or not all(math.isfinite(v) for v in offset):
            raise ValueError(f"offset must be 3 finite numbers, got {offset}")
        self._offset = tuple(float(v) for v in offset)
        self._turn_radius = turn_radius_m
        model = ReferencePath.holding(np.zeros(3))
        self._table_path = self.DeclareAbstractInputPort("table_path", AbstractValue.Make(model))
        self._speed = self.DeclareVectorInputPort("table_speed", 1)
        self._lead = self.DeclareVectorInputPort("lead_velocity", 3)
        self._hold = self.DeclareVectorInputPort("hold", 1)
        self._output = self.DeclareAbstractOutputPort(
            "reference_path", lambda: AbstractValue.Make(model), self._calc_reference)
        self._last = self.DeclareAbstractState(AbstractValue.Make([None]))  # [path or None]
        if self._max_ahead > 0:
            self.DeclarePeriodicUnrestrictedUpdateEvent(period_s, 0.0, self._remember)

    def robot_path(self, table_path: ReferencePath, t: float, speed: float | None,
                   lead: np.ndarray | None = None, hold: float = 0.0,
                   last: ReferencePath | None = None) -> ReferencePath:
        """The robot's reference from time t (see the class docstring); `last`: the
        last reference remembered (None: none yet)."""
        hold = float(np.clip(hold, 0.0, 1.0))
        if hold == 1.0:
            return self._held(table_path, t, lead, last)
        following = self._following(table_path, t, speed, lead, last)
        if hold == 0.0:
            return following
        times = np.linspace(t, max(following.end_time, t + 1.0), BLEND_SAMPLES)
        poses = following.poses(times)
        towards = self._held(table_path, t, lead, last).poses(times) - poses
        towards[:, 2] = wrap_angle(towards[:, 2])
        return ReferencePath.from_samples(times, poses + hold * towards)

    def _held(self, table_path: ReferencePath, t: float, lead: np.ndarray | None,
              last: ReferencePath | None) -> ReferencePath:
        """The table's pose at t held, moved by the lead twist, offset to the robot."""
        times, table = np.array([t, t + 1.0]), np.tile(table_path.pose(t), (2, 1))
        if lead is not None:
            table = self._led(t, times, table, lead, last)
        return ReferencePath.from_samples(times, self._robot_poses(times, table))

    def _following(self, table_path: ReferencePath, t: float, speed: float | None,
                   lead: np.ndarray | None, last: ReferencePath | None) -> ReferencePath:
        """The table path from t, led by the lead twist, offset and re-timed."""
        times, table = sampled_path(table_path, t_from=t)
        if lead is not None:
            table = self._led(t, times, table, lead, last)
        poses = self._robot_poses(times, table)
        if (speed is None and len(times) < 2) or (speed is not None and speed < _STILL_MPS):
            return ReferencePath.holding(poses[0], t)
        if speed is None:
            if _mean_speed(times, poses) <= self._max_speed:
                return ReferencePath.from_samples(times, poses)
            speed = self._max_speed
        return retime_at_speed((times, poses), min(speed, self._max_speed), t,
                               self._turn_radius)

    def _led(self, t: float, times: np.ndarray, table: np.ndarray, lead: np.ndarray,
             last: ReferencePath | None) -> np.ndarray:
        """Table poses at `times` from t led by `lead` (`led_poses`), then turned about
        the pivot so that the robot's heading at t continues `last`'s: by as much as `last`
        was ahead in the lead turn's sense, at most max_heading_ahead_rad times the lead's
        share of its full rate (none once the lead stops turning or turns back)."""
        led = led_poses(times - t + self._lead_ahead, table, lead, self._full_lead_turn)
        if last is None or self._max_ahead == 0:
            return led
        now = led[0, 2] + self._offset[2]  # the robot's heading the path gives now
        ahead = wrap_angle(last.pose(t)[2] - now) * np.sign(lead[2])  # in the lead's sense
        share = min(1.0, abs(float(lead[2])) / self._full_lead_turn)
        kept = float(np.clip(ahead, 0.0, self._max_ahead * share)) * np.sign(lead[2])
        return turned_about(led, self._pivot, kept)

    def _robot_poses(self, times: np.ndarray, table: np.ndarray) -> np.ndarray:
        return turned_toward_travel(times, offset_poses(table, self._offset), self._turn_to_travel)

    def _calc_reference(self, context, output: AbstractValue) -> None:
        speed = float(self._speed.Eval(context)[0]) if self._speed.HasValue(context) else None
        lead = self._lead.Eval(context) if self._lead.HasValue(context) else None
        hold = float(self._hold.Eval(context)[0]) if self._hold.HasValue(context) else 0.0
        last = context.get_abstract_state(self._last).get_value()[0]
        output.set_value(self.robot_path(self._table_path.Eval(context), context.get_time(),
                                         speed, lead, hold, last))

    def _remember(self, context, state) -> None:
        state.get_mutable_abstract_state(self._last).set_value([self._output.Eval(context)])
