"""Benchmark: where a simulated second goes, system by system, and the real-time factor.

    .venv/bin/python benchmarks/bench_realtime.py [--quick] [--untimed]

For `stand` (3 s), `walk --speed 0.4` (2 m), `follow` and `carry` (their defaults), one
run with every LeafSystem's Python callbacks timed (`scenarios.callback_timing`): each
system's exclusive wall time per simulated second (ms/s) and its calls per simulated
second; `C++ (plant step, Drake systems, framework)` is the run's wall time that no
Python callback took. `--untimed` also runs each scenario without the switch first (the
baseline: what the timing itself costs, in the real-time factor). `--quick`: stand and
walk only.
"""

from __future__ import annotations

import argparse

from drake_carry.commands import carry, follow, stand, walk
from drake_carry.scenarios.callback_timing import CallbackTimes, timed_callbacks

CASES = (  # name, command module, its arguments
    ("stand", stand, ["--duration", "3"]),
    ("walk --speed 0.4", walk, ["--path", "straight", "--speed", "0.4", "--distance", "2"]),
    ("follow", follow, []),
    ("carry", carry, []),
)
CPP = "C++ (plant step, Drake systems, framework)"


def run_case(command, argv: list[str]) -> dict:
    """The command's JSON report for `argv`."""
    parser = argparse.ArgumentParser()
    command.add_arguments(parser)
    report, _ = command.run(parser.parse_args([*argv, "--quiet"]))
    return report


def split_table(times: CallbackTimes, duration_s: float, wall_s: float) -> list[tuple]:
    """Rows (system, ms per simulated s, calls per simulated s, share of the wall %),
    the largest first, the C++ remainder last."""
    rows = [(name, 1e3 * seconds / duration_s, times.calls[name] / duration_s,
             100 * seconds / wall_s) for name, seconds in times.seconds.items()]
    rows.sort(key=lambda row: -row[1])
    rest = wall_s - times.total_s
    return [*rows, (CPP, 1e3 * rest / duration_s, None, 100 * rest / wall_s)]


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="stand and walk only")
    parser.add_argument("--untimed", action="store_true",
                        help="also each run without the timing switch (its cost)")
    args = parser.parse_args(argv)
    summary = []
    for name, command, case_argv in CASES[:2] if args.quick else CASES:
        untimed = run_case(command, case_argv)["realtime_factor"] if args.untimed else None
        with timed_callbacks() as times:
            report = run_case(command, case_argv)
        duration, rtf = report["duration_s"], report["realtime_factor"]
        wall = duration / rtf
        print(f"\n`{name}`: {duration:.1f} simulated s in {wall:.1f} s, real-time factor "
              f"{rtf:.3f}\n")
        print("| system | wall per simulated s (ms) | calls per simulated s | share (%) |")
        print("|---|---|---|---|")
        for system, ms, calls, share in split_table(times, duration, wall):
            calls_text = "" if calls is None else f"{calls:.0f}"
            print(f"| {system} | {ms:.0f} | {calls_text} | {share:.1f} |", flush=True)
        summary.append((name, rtf, untimed))
    print("\n| scenario | real-time factor (timed) | real-time factor (untimed) |")
    print("|---|---|---|")
    for name, rtf, untimed in summary:
        print(f"| `{name}` | {rtf:.3f} | {'' if untimed is None else f'{untimed:.3f}'} |")


if __name__ == "__main__":
    main()
