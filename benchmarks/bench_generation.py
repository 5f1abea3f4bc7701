"""Median time of one generated table trajectory over the dataset's start/goal pairs,
beside Crocoddyl's FDDP on the same discrete problem (fixed at our optimal step h).

Run with `make bench` (or `python benchmarks/bench_generation.py`).
"""

from __future__ import annotations

import time

import numpy as np

from drake_carry.study.data import Dataset
from drake_carry.study.distances import path_distances
from drake_carry.table_model.generation import GeneratorSettings, TrajectoryGenerator, initial_guess
from drake_carry.table_model.weights import PAPER_WEIGHTS


def main(argv: list[str] | None = None) -> None:
    """Takes no options (`argv` is accepted for `run.py`)."""
    import crocoddyl_peer  # benchmark-only dependency

    trajectories = Dataset().trajectories()
    free_time = TrajectoryGenerator(PAPER_WEIGHTS)
    n = free_time.settings.n_intervals
    rows = []
    for measured in trajectories:
        start, goal = measured.table[0], measured.table[-1]
        ours = free_time.generate(start, goal)
        h = float(ours.t[1] - ours.t[0])
        fixed = TrajectoryGenerator(PAPER_WEIGHTS, GeneratorSettings(min_step=h, max_step=h))
        ours_fixed = fixed.generate(start, goal)
        states, controls, _ = initial_guess(np.concatenate([start, np.zeros(3)]), goal, n)
        began = time.perf_counter()
        croc_states, croc_cost, croc_iterations = crocoddyl_peer.solve_generation(
            start, goal, h, n, PAPER_WEIGHTS, states, controls)
        croc_time = time.perf_counter() - began
        gap = path_distances(croc_states[:, :3], ours_fixed.poses).d_xy
        rows.append((measured.name, 1e3 * ours.solve_time_s, ours.iterations,
                     1e3 * ours_fixed.solve_time_s, ours_fixed.iterations, 1e3 * croc_time,
                     croc_iterations, ours_fixed.cost, croc_cost, gap))
    header = ("trajectory", "ours free-T (ms)", "iters", "ours fixed-T (ms)", "iters",
              "FDDP fixed-T (ms)", "iters", "ours cost", "FDDP cost", "path gap (m)")
    print("Table OC generation: Newton shooting (MathematicalProgram QP steps) vs Crocoddyl FDDP")
    print(" | ".join(header))
    for row in rows:
        print(f"{row[0]} | {row[1]:.1f} | {row[2]} | {row[3]:.1f} | {row[4]} | {row[5]:.1f} | "
              f"{row[6]} | {row[7]:.6f} | {row[8]:.6f} | {row[9]:.2e}")
    columns = np.array([row[1:] for row in rows], dtype=float)
    median = np.median(columns, axis=0)
    print(f"median | {median[0]:.1f} | {median[1]:.0f} | {median[2]:.1f} | {median[3]:.0f} | "
          f"{median[4]:.1f} | {median[5]:.0f} | | | {median[8]:.2e}")


if __name__ == "__main__":
    main()
