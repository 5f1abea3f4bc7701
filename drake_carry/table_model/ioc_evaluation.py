"""Inner solves of the IOC: one OC solve per measured trajectory, in parallel processes.

Each task carries everything it needs (weights, settings, the measured trajectory, its
warm start) and builds its own `TrajectoryGenerator` in the worker (about 1.5 ms, small
beside a 60-150 ms solve), so workers keep no state between tasks and the results do
not depend on which worker ran what: one worker or many give the same numbers.

Workers run with single-threaded BLAS: the solver's matrices are small (~160 x 160),
and OpenBLAS threads on a shared 2-core machine made each solve about 5x slower.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
from concurrent.futures import ProcessPoolExecutor
from typing import Sequence

from drake_carry.study.data import MeanTrajectory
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


def _ignore_interrupts() -> None:
    """Workers leave Ctrl-C to the parent, which stops the run cleanly."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


BLAS_THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def default_workers() -> int:
    return os.cpu_count() or 1


class InnerSolver:
    """Solves the OC problem for a list of measured trajectories; a context manager
    holding a pool of `workers` spawned processes (even for one worker: single-threaded
    BLAS can only be chosen before a process loads numpy)."""

    def __init__(self, settings: GeneratorSettings = GeneratorSettings(), workers: int = 1
                 ) -> None:
        self.settings = settings
        self.workers = workers
        self.solves = 0
        self._pool: ProcessPoolExecutor | None = None

    def __enter__(self) -> "InnerSolver":
        if self.workers < 1:
            raise ValueError("at least one worker is needed")
        for variable in BLAS_THREAD_VARIABLES:  # inherited by the spawned workers
            os.environ.setdefault(variable, "1")
        self._pool = ProcessPoolExecutor(
            self.workers, mp_context=multiprocessing.get_context("spawn"),
            initializer=_ignore_interrupts)
        return self

    def __exit__(self, *exc_info) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=exc_info[0] is None, cancel_futures=True)
            self._pool = None

    def solve(self, weights: CostWeights, trajectories: Sequence[MeanTrajectory],
              warm_starts: Sequence[TableTrajectory | None] | None = None) -> list[Comparison]:
        """One comparison per trajectory, in order."""
        starts = warm_starts if warm_starts is not None else [None] * len(trajectories)
        tasks = [(weights, self.settings, measured, start)
                 for measured, start in zip(trajectories, starts)]
        if self._pool is None:
            raise RuntimeError("InnerSolver.solve outside its `with` block")
        self.solves += len(tasks)
        return list(self._pool.map(_solve, tasks))
