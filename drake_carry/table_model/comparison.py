"""The OC model against measured mean trajectories: generate from each first pose to
each last pose and score the distance (paper Sec. II-B.3).

d_xy compares the paths' shapes, so it scores the motion alone; d_theta, d_xy_time and
the duration are by time, so they score the whole trajectory, its rests included."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from drake_carry.study.data import MeanTrajectory
from drake_carry.study.distances import N_POINTS, TimedSamples, d_xy
from drake_carry.table_model.generation import TableTrajectory, TrajectoryGenerator


@dataclass(frozen=True)
class Comparison:
    """One measured mean trajectory beside the OC trajectory between its end poses."""

    measured: MeanTrajectory
    generated: TableTrajectory
    d_xy: float
    d_theta: float
    d_xy_time: float
    measured_timed: TimedSamples = field(repr=False, compare=False)

    def with_rests(self, rest_s: tuple[float, float]) -> "Comparison":
        """The same motion between rests of `rest_s` (s), scored again."""
        return _scored(self.measured, dataclasses.replace(self.generated, rest_s=rest_s),
                       self.d_xy, self.measured_timed)

    @property
    def duration_error(self) -> float:
        """Generated over measured duration, minus one."""
        return self.generated.duration_s / self.measured.duration_s - 1.0

    def row(self) -> dict:
        return {
            "trajectory": self.measured.name, "d_xy": self.d_xy, "d_theta": self.d_theta,
            "d_xy_time": self.d_xy_time, "duration_s": self.generated.duration_s,
            "rest_s": list(self.generated.rest_s),
            "human_duration_s": self.measured.duration_s,
            "duration_error": self.duration_error, "success": self.generated.success,
            "iterations": self.generated.iterations,
            "solve_time_s": self.generated.solve_time_s,
        }


def compare_one(generator: TrajectoryGenerator, measured: MeanTrajectory,
                warm_start: TableTrajectory | None = None) -> Comparison:
    """Generate between the measured end poses (optionally from `warm_start`) and score."""
    generated = generator.generate(measured.table[0], measured.table[-1], warm_start,
                                   trip=measured.direction)
    return _scored(measured, generated, d_xy(measured.table, generated.poses),
                   TimedSamples.of(measured.table))


def _scored(measured: MeanTrajectory, generated: TableTrajectory, path_distance: float,
            measured_timed: TimedSamples) -> Comparison:
    timed = TimedSamples.of(generated.timed_poses(N_POINTS))
    return Comparison(measured, generated, path_distance, measured_timed.d_theta(timed),
                      measured_timed.d_xy_time(timed), measured_timed)


def summarise(comparisons: list[Comparison]) -> dict:
    """Per-trajectory rows and their means and standard deviations."""
    rows = [c.row() for c in comparisons]
    summary: dict = {"rows": rows}
    for key in ("d_xy", "d_theta", "d_xy_time", "duration_error"):
        values = np.array([row[key] for row in rows])
        summary[f"{key}_mean"] = float(values.mean())
        summary[f"{key}_std"] = float(values.std())
    summary["duration_abs_error_max"] = float(max(abs(row["duration_error"]) for row in rows))
    summary["all_succeeded"] = all(row["success"] for row in rows)
    return summary
