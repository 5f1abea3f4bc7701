"""Inner solves of the IOC: one OC solve per measured trajectory, on a sweep engine.

Each task carries everything it needs (weights, settings, the measured trajectory, its
warm start) and builds its own `TrajectoryGenerator` where it runs (about 1.5 ms, small
beside a 60-150 ms solve), so workers keep no state between tasks and the results do
not depend on which worker ran what: in-process, a local pool or a Dask cluster give the
same numbers (`drake_carry.sweep.engine`).
"""

from __future__ import annotations

import threading
from typing import Sequence

from drake_carry.study.data import MeanTrajectory
from drake_carry.sweep.engine import Engine, SerialEngine
from drake_carry.table_model.comparison import Comparison, compare_one
from drake_carry.table_model.generation import (
    GeneratorSettings,
    TableTrajectory,
    TrajectoryGenerator,
)
from drake_carry.table_model.weights import CostWeights


def _solve(task: tuple[CostWeights, GeneratorSettings, MeanTrajectory,
                       TableTrajectory | None]) -> Comparison:
    weights, settings, measured, warm_start = task
    return compare_one(TrajectoryGenerator(weights, settings), measured, warm_start)


class InnerSolver:
    """Solves the OC problem for a list of measured trajectories on `engine` (default: in
    this process); counts the solves. Safe to call from several threads."""

    def __init__(self, settings: GeneratorSettings = GeneratorSettings(),
                 engine: Engine | None = None) -> None:
        self.settings = settings
        self.engine = engine if engine is not None else SerialEngine()
        self.solves = 0
        self._lock = threading.Lock()

    def solve(self, weights: CostWeights, trajectories: Sequence[MeanTrajectory],
              warm_starts: Sequence[TableTrajectory | None] | None = None) -> list[Comparison]:
        """One comparison per trajectory, in order."""
        starts = warm_starts if warm_starts is not None else [None] * len(trajectories)
        tasks = [(weights, self.settings, measured, start)
                 for measured, start in zip(trajectories, starts)]
        with self._lock:
            self.solves += len(tasks)
        return self.engine.map(_solve, tasks)
