"""Benchmark: dynamic walks of TALOS (NMPC WPG -> whole-body controller -> plant).

    .venv/bin/python benchmarks/bench_walk.py [--quick]

One `drake-carry walk` per row: the issue's cases (straight 2 m at 0.2 m/s, a turn,
0.4 m/s, sideways, backward, the paper's WPG timing) and faster straight walks to find
the fastest speed that stays up (`mean_speed`: distance over the stepping time, which
`speed_2s`: the best 2 s mean CoM speed; the footstep reach caps both below the asked
speed). Prints whether it fell, the tracking errors, the
controller tick and NMPC iteration times (medians) and the real-time factor.
"""

from __future__ import annotations

import argparse

from drake_carry.commands import walk

CASES = (  # path, speed m/s, distance m, walking config
    ("straight", 0.2, 2.0, "fast"), ("turn", 0.2, 2.0, "fast"), ("straight", 0.4, 2.0, "fast"),
    ("sideways", 0.2, 1.0, "fast"), ("backward", 0.2, 1.0, "fast"),
    ("sideways", 0.4, 1.0, "fast"), ("backward", 0.4, 1.0, "fast"), ("turn", 0.4, 2.0, "fast"),
    ("straight", 0.2, 2.0, "paper"),
    ("straight", 0.6, 3.0, "fast"), ("straight", 0.8, 3.0, "fast"), ("straight", 1.0, 3.0, "fast"),
)
COLUMNS = ("path", "speed", "config", "fell", "distance_m", "mean_speed", "speed_2s",
           "com_rmse_mm", "landing_max_mm", "qp_failures", "nmpc_ms", "wbc_ms", "rtf")


def _walk(path: str, speed: float, distance: float, config: str) -> dict:
    parser = argparse.ArgumentParser()
    walk.add_arguments(parser)
    args = parser.parse_args(["--path", path, "--speed", str(speed), "--distance", str(distance),
                              "--config", config])
    report, _ = walk.run(args)
    return report


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="only the first three cases")
    args = parser.parse_args(argv)
    print(" ".join(f"{c:>12}" for c in COLUMNS), flush=True)
    for path, speed, distance, config in CASES[:3] if args.quick else CASES:
        r = _walk(path, speed, distance, config)
        values = (path, f"{speed:g}", config, str(r["fell"]), f"{r['distance_m']:.2f}",
                  f"{r['mean_speed_mps']:.2f}", f"{r['sustained_speed_mps']:.2f}",
                  f"{r['com_tracking_rmse_m'] * 1e3:.1f}",
                  f"{r['foot_landing_error_max_m'] * 1e3:.1f}",
                  str(r["qp_failures"]), f"{r['nmpc_ms_median']:.2f}", f"{r['wbc_ms_median']:.3f}",
                  f"{r['realtime_factor']:.2f}")
        print(" ".join(f"{v:>12}" for v in values), flush=True)


if __name__ == "__main__":
    main()
