"""Benchmark: wall time and inner solves of a full IOC fit on the shared data.

    .venv/bin/python benchmarks/bench_ioc.py [--workers 2] [--max-evals 800]
                                             [--criterion paper] [--model extended]

Runs `drake-carry ioc` as users do (a fresh process, no resume; by default the run that
made the shipped `fitted` weights) and prints one table row; slow by design (minutes),
so it is not a test. Target: under 10 minutes on 2 cores.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

COLUMNS = ("model", "criterion", "workers", "evaluations", "inner solves", "inner failures",
           "wall (s)", "wall per evaluation (s)", "d_xy mean (m)", "d_theta mean (rad)")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--max-evals", type=int, default=800)
    parser.add_argument("--criterion", default="paper")
    parser.add_argument("--model", default="extended")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as scratch:
        command = [sys.executable, "-m", "drake_carry.cli", "ioc", "--json", "--quiet",
                   "--workers", str(args.workers), "--max-evals", str(args.max_evals),
                   "--model", args.model, "--criterion", args.criterion,
                   "--out", str(Path(scratch) / "evaluations.csv")]
        began = time.perf_counter()
        result = subprocess.run(command, capture_output=True, text=True)
        wall = time.perf_counter() - began
    if result.returncode != 0:
        sys.exit(f"ioc failed ({result.returncode}): {result.stderr.strip()}")
    report = json.loads(result.stdout.strip().splitlines()[-1])
    values = (args.model, args.criterion, args.workers, report["evaluations"],
              report["inner_solves"], report["failures"], f"{wall:.0f}",
              f"{wall / report['evaluations']:.2f}",
              f"{report['d_xy_mean']:.4f}", f"{report['d_theta_mean']:.4f}")
    widths = [max(len(c), len(str(v))) for c, v in zip(COLUMNS, values)]
    print("  ".join(c.rjust(w) for c, w in zip(COLUMNS, widths)))
    print("  ".join(str(v).rjust(w) for v, w in zip(values, widths)))


if __name__ == "__main__":
    main()
