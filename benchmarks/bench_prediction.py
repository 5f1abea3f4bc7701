"""Timing one prediction update (N0=50, N_OC=100) inside the Diagram, beside Crocoddyl.

The Drake side replays one measured mean trajectory through the assessment Diagram
(TrajectoryReplay -> TablePredictor -> PredictionRecorder) and times every simulator
advance over one sample, which runs one predictor update: with the default step (a
Riccati recursion) and, as the baselines, with its KKT system solved by banded LU and with
Clarabel solving the step's QP.
The peer is Crocoddyl's FDDP on the same problem (same dynamics, costs and free
initial state), fed the same measurement windows and warm-started the same way, with its
action models written in Python as the authors' were. Run: `python benchmarks/bench_prediction.py`
(after `make bench`, which installs crocoddyl).
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import crocoddyl
import numpy as np
from pydrake.systems.analysis import Simulator

from drake_carry.scenarios.prediction_assessment import replay_diagram, settings_for
from drake_carry.study.data import Dataset
from drake_carry.systems.table_predictor import PredictorStatus
from drake_carry.table_model.collocation import CollocationSettings
from drake_carry.table_model.dynamics import state_derivative, state_jacobian
from drake_carry.table_model.generation import control_scale
from drake_carry.table_model.prediction import (
    PredictionSettings,
    guess_from_measurements,
    unwrap_measurements,
)
from drake_carry.table_model.sqp import Layout
from drake_carry.table_model.weights import PAPER_WEIGHTS, CostWeights


class TableStep(crocoddyl.ActionModelAbstract):
    """One Euler interval of the table: control effort, plus tracking when `target` is set."""

    def __init__(self, step: float, effort: np.ndarray, tracking: np.ndarray) -> None:
        super().__init__(crocoddyl.StateVector(6), 3)
        self.step, self.effort, self.tracking = step, effort, tracking
        self.target: np.ndarray | None = None

    def calc(self, data, x, u=None) -> None:
        u = np.zeros(3) if u is None else u
        data.xnext[:] = x + self.step * state_derivative(x, u)
        data.cost = float(np.sum((self.effort * u) ** 2))
        if self.target is not None:
            data.cost += float(np.sum((self.tracking * (x[:3] - self.target)) ** 2))

    def calcDiff(self, data, x, u=None) -> None:
        u = np.zeros(3) if u is None else u
        data.Fx[:, :] = np.eye(6) + self.step * state_jacobian(x)
        data.Fu[:, :] = 0.0
        data.Fu[3:, :] = self.step * np.eye(3)
        data.Lu[:] = 2.0 * self.effort ** 2 * u
        data.Luu[:, :] = np.diag(2.0 * self.effort ** 2)
        data.Lx[:] = 0.0
        data.Lxx[:, :] = 0.0
        if self.target is not None:
            data.Lx[:3] = 2.0 * self.tracking ** 2 * (x[:3] - self.target)
            data.Lxx[:3, :3] = np.diag(2.0 * self.tracking ** 2)


class FreeStart(crocoddyl.ActionModelAbstract):
    """A first node whose control is the initial state (FDDP fixes x0; the problem frees it)."""

    def __init__(self) -> None:
        super().__init__(crocoddyl.StateVector(6), 6)

    def calc(self, data, x, u=None) -> None:
        data.xnext[:] = np.zeros(6) if u is None else u
        data.cost = 0.0

    def calcDiff(self, data, x, u=None) -> None:
        data.Fx[:, :] = 0.0
        data.Fu[:, :] = np.eye(6)


class CrocoddylPredictor:
    """The prediction problem as a Crocoddyl shooting problem solved by FDDP."""

    def __init__(self, settings: PredictionSettings, weights: CostWeights) -> None:
        self.settings = settings
        effort = np.sqrt(settings.step / settings.dt_ref) * control_scale(weights, settings.dt_ref)
        tracking = np.sqrt([settings.position_weight, settings.position_weight,
                            settings.heading_weight])
        self.steps = [TableStep(settings.step, effort, tracking) for _ in range(settings.n_oc - 1)]
        terminal = TableStep(settings.step, effort, tracking)
        problem = crocoddyl.ShootingProblem(np.zeros(6), [FreeStart(), *self.steps], terminal)
        self.solver = crocoddyl.SolverFDDP(problem)
        self.xs: list[np.ndarray] | None = None
        self.us: list[np.ndarray] | None = None

    def update(self, poses: np.ndarray, max_iterations: int) -> tuple[np.ndarray, int]:
        """Predicted poses (N_OC - N0 + 1, 3) and FDDP iterations for one window."""
        settings = self.settings
        reference = None if self.xs is None else self.xs[2][2]
        measured = unwrap_measurements(poses, reference)
        for k, model in enumerate(self.steps[:settings.n0]):
            model.target = measured[k]
        if self.xs is None:
            layout = Layout(settings.n_oc - 1)
            states, controls, _ = layout.split(
                guess_from_measurements(layout, measured, settings.step))
            xs = [np.zeros(6), *states]
            us = [states[0], *controls]
        else:  # shifted by one sample
            last = self.xs[-1] + settings.step * state_derivative(self.xs[-1], np.zeros(3))
            xs = [np.zeros(6), *self.xs[2:], last]
            us = [self.xs[2], *self.us[2:], np.zeros(3)]
        self.solver.solve(xs, us, max_iterations, False)
        self.xs, self.us = [np.array(x) for x in self.solver.xs], [np.array(u)
                                                                  for u in self.solver.us]
        return np.array(self.xs[settings.n0:])[:, :3], int(self.solver.iter)


class Timer:
    """Wall and CPU (this process) time of a block, in ms."""

    def __enter__(self) -> "Timer":
        self._wall, self._cpu = time.perf_counter(), time.process_time()
        return self

    def __exit__(self, *_) -> None:
        self.ms = (1e3 * (time.perf_counter() - self._wall),
                   1e3 * (time.process_time() - self._cpu))


def drake_update_times(trajectory, settings: PredictionSettings, weights: CostWeights
                       ) -> tuple[np.ndarray, list[np.ndarray]]:
    """(wall, CPU) ms of each simulator advance over one sample (one update), and paths."""
    diagram, _, recorder = replay_diagram(trajectory, settings, weights)
    simulator = Simulator(diagram)
    simulator.Initialize()
    advance = []
    for k in range(len(trajectory.t) - 1):
        with Timer() as timer:
            simulator.AdvanceTo(trajectory.t[k] + 0.5 * trajectory.dt)
        advance.append(timer.ms)
    fresh = [(i, r) for i, r in enumerate(recorder.records(simulator.get_context()))
             if r.status[0] == PredictorStatus.OK]
    fresh = fresh[1:]  # the first, cold solve is not an update
    return np.array([advance[i] for i, _ in fresh]), [r.path.poses for _, r in fresh]


def crocoddyl_times(trajectory, settings: PredictionSettings, weights: CostWeights,
                    max_iterations: int) -> tuple[np.ndarray, np.ndarray, list[np.ndarray]]:
    peer = CrocoddylPredictor(settings, weights)
    times, iterations, paths = [], [], []
    for k in range(settings.n0 - 1, len(trajectory.t) - 1):
        window = trajectory.table[k - settings.n0 + 1:k + 1]
        with Timer() as timer:
            poses, count = peer.update(window, max_iterations if k >= settings.n0 else 50)
        times.append(timer.ms)
        iterations.append(count)
        paths.append(poses)
    return np.array(times[1:]), np.array(iterations[1:]), paths[1:]


def max_difference(ours: list[np.ndarray], theirs: list[np.ndarray]) -> float:
    """The largest distance (m, per axis) between two runs' predicted positions."""
    return max(float(np.max(np.abs(a[:, :2] - b[:, :2]))) for a, b in zip(ours, theirs))


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trajectory", default="d1_p4_gris_1")
    parser.add_argument("--n0", type=int, default=50)
    parser.add_argument("--noc", type=int, default=100)
    args = parser.parse_args(argv)
    trajectory = Dataset().trajectory(args.trajectory)
    settings = settings_for(trajectory, args.n0, args.noc)
    update_ms, ours = drake_update_times(trajectory, settings, PAPER_WEIGHTS)
    rows = [("drake-carry TablePredictor (in the Diagram)", update_ms, None, 0.0)]
    for label, solver in (("the same, its KKT system by banded LU", "banded"),
                          ("the same, its step QP by Clarabel", "clarabel")):
        baseline = dataclasses.replace(settings, solver=CollocationSettings(qp_solver=solver))
        baseline_ms, baseline_paths = drake_update_times(trajectory, baseline, PAPER_WEIGHTS)
        rows.append((label, baseline_ms, None, max_difference(ours, baseline_paths)))
    for label, budget in (("Crocoddyl FDDP, warm, <= 10 iterations", 10),
                          ("Crocoddyl FDDP, warm, 1 iteration", 1)):
        times, iterations, paths = crocoddyl_times(trajectory, settings, PAPER_WEIGHTS, budget)
        rows.append((label, times, iterations, max_difference(ours, paths)))
    print(f"prediction update, N0={args.n0}, N_OC={args.noc}, {trajectory.name}, "
          f"T_OC={1e3 * trajectory.dt:.1f} ms, {len(update_ms)} updates")
    print(f"{'solver':<42}{'wall median (ms)':>17}{'wall p95 (ms)':>14}{'CPU median (ms)':>16}"
          f"{'CPU p95 (ms)':>13}{'FDDP iterations':>16}{'max |dxy| vs ours (m)':>23}")
    for label, times, iterations, difference in rows:
        wall, cpu = times[:, 0], times[:, 1]
        count = "-" if iterations is None else f"{np.mean(iterations):.2f}"
        print(f"{label:<42}{np.median(wall):>17.2f}{np.percentile(wall, 95):>14.2f}"
              f"{np.median(cpu):>16.2f}{np.percentile(cpu, 95):>13.2f}{count:>16}"
              f"{difference:>23.1e}")


if __name__ == "__main__":
    main()
