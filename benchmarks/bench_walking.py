"""Benchmark: time of one NMPC iteration (yaw QP + position QP, coefficient updates
included) of the walking pattern generator, per configuration and path. Wall-clock
times include any contention on the machine; CPU times are this process's only."""

from __future__ import annotations

import numpy as np

from drake_carry.walking import load_walking_config, plan_walk, standard_path

CASES = (("paper", "straight", 0.15), ("paper", "turn", 0.15),
         ("fast", "straight", 0.4), ("fast", "turn", 0.3), ("fast", "sideways", 0.2))


def main(argv: list[str] | None = None) -> None:
    """Takes no options (`argv` is accepted for `run.py`)."""
    header = ("config", "path", "speed_mps", "iterations", "nmpc_ms_median", "nmpc_ms_p95",
              "nmpc_cpu_ms_median", "nmpc_cpu_ms_p95")
    rows = []
    for config_name, path, speed in CASES:
        config = load_walking_config(config_name)
        plan = plan_walk(standard_path(path, speed, config.initial_double_support_s), config)
        wall, cpu = 1e3 * plan.solve_times_s, 1e3 * plan.solve_cpu_times_s
        rows.append((config_name, path, f"{speed:.2f}", str(len(wall)),
                     f"{np.median(wall):.2f}", f"{np.percentile(wall, 95):.2f}",
                     f"{np.median(cpu):.2f}", f"{np.percentile(cpu, 95):.2f}"))
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(header)]
    print("  ".join(h.ljust(w) for h, w in zip(header, widths)))
    for row in rows:
        print("  ".join(v.ljust(w) for v, w in zip(row, widths)))
    print("target: median <= 5 ms per NMPC iteration")


if __name__ == "__main__":
    main()
