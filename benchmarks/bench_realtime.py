"""Benchmark: where a simulated second goes, system by system, and the real-time factor.

    python benchmarks/bench_realtime.py [--quick] [--repeat N] [--baseline REV]

First the carry's plant alone (TALOS and the table, SAP at 1 ms, TALOS's joints held by
Drake's C++ `PidController`: no Python in the loop), the ceiling of every scenario's
real-time factor on this machine. Then, for `stand` (3 s), `walk --speed 0.4` (2 m),
`follow` and `carry` (their defaults), one run with every LeafSystem's Python callbacks
timed (`scenarios.callback_timing`), the controller solving in this process: each
system's exclusive wall time per simulated second (ms/s) and its calls per simulated
second; `C++ (plant step, Drake systems, framework)` is the run's wall time that no
Python callback took. Then each scenario untimed, alternately with the whole-body QP
solved in this process and in its own (`DRAKE_CARRY_CONTROLLER_PROCESS`, the command
line's default on two cores or more), `--repeat` times each (1 by default), with the
medians' ratio and the controller's median tick in its own process (where the report
has it: stand and walk). `--quick`: stand and
walk only. `--baseline REV`: instead, each scenario untimed by the command line of this
checkout and of the git revision REV (a temporary worktree), alternately `--repeat` times
each (3 by default: on this virtual machine one run's factor can move by a third with
the CPU time its host steals), with the ratio of their median real-time factors.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.controllers import PidController
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from drake_carry.commands import carry, follow, stand, walk
from drake_carry.cores import CONTROLLER_PROCESS_VARIABLE
from drake_carry.robot.table import add_table
from drake_carry.robot.talos import add_talos_world
from drake_carry.scenarios.callback_timing import CallbackTimes, timed_callbacks
from drake_carry.scenarios.carry import CarryScenario, layout

REPOSITORY = Path(__file__).resolve().parents[1]
CASES = (  # name, command module, its arguments
    ("stand", stand, ["--duration", "3"]),
    ("walk --speed 0.4", walk, ["--path", "straight", "--speed", "0.4", "--distance", "2"]),
    ("follow", follow, []),
    ("carry", carry, []),
)
CPP = "C++ (plant step, Drake systems, framework)"


def plant_alone_realtime_factor(seconds: float = 1.0) -> float:
    """The real-time factor of the carry's plant with no Python in the loop: TALOS and the
    table standing on the floor before it, SAP at 1 ms, each actuated joint held at
    half-sitting by Drake's C++ PidController (800 N m/rad, 40 N m s/rad). Raises
    RuntimeError if TALOS's pelvis dropped more than 0.1 m (the timing would be of a
    fall)."""
    builder = DiagramBuilder()
    plant, _, talos = add_talos_world(builder)
    table = add_table(plant)
    plant.SetDefaultFloatingBaseBodyPose(table, layout(1, CarryScenario().hold_forward_m).X_WT)
    plant.Finalize()
    joints = [plant.get_joint_actuator(i).joint().index()
              for i in plant.GetJointActuatorIndices(talos)]  # in the actuation's order
    selector = plant.MakeStateSelectorMatrix(joints)  # the plant's state -> [q; v] of those
    n = len(joints)
    pid = builder.AddSystem(PidController(selector, np.full(n, 800.0), np.zeros(n),
                                          np.full(n, 40.0)))
    start = plant.CreateDefaultContext()
    held = builder.AddSystem(
        ConstantVectorSource(selector @ plant.GetPositionsAndVelocities(start)))
    builder.Connect(plant.get_state_output_port(), pid.get_input_port_estimated_state())
    builder.Connect(held.get_output_port(), pid.get_input_port_desired_state())
    builder.Connect(pid.get_output_port_control(), plant.get_actuation_input_port(talos))
    simulator = Simulator(builder.Build())
    simulator.Initialize()
    began = time.perf_counter()
    simulator.AdvanceTo(seconds)
    wall = time.perf_counter() - began
    context = plant.GetMyContextFromRoot(simulator.get_context())
    pelvis_z = plant.GetPositions(context, talos)[6]
    if pelvis_z < plant.GetPositions(start, talos)[6] - 0.1:
        raise RuntimeError(f"TALOS fell in the plant-alone timing (pelvis at {pelvis_z:.2f} m)")
    return seconds / wall


def run_case(command, argv: list[str], own_process: bool = False) -> dict:
    """The command's JSON report for `argv`, the controller solving in its own process or
    in this one."""
    parser = argparse.ArgumentParser()
    command.add_arguments(parser)
    os.environ[CONTROLLER_PROCESS_VARIABLE] = "on" if own_process else "off"
    try:
        report, _ = command.run(parser.parse_args([*argv, "--quiet"]))
    finally:
        del os.environ[CONTROLLER_PROCESS_VARIABLE]
    return report


def split_table(times: CallbackTimes, duration_s: float, wall_s: float) -> list[tuple]:
    """Rows (system, ms per simulated s, calls per simulated s, share of the wall %),
    the largest first, the C++ remainder last."""
    rows = [(name, 1e3 * seconds / duration_s, times.calls[name] / duration_s,
             100 * seconds / wall_s) for name, seconds in times.seconds.items()]
    rows.sort(key=lambda row: -row[1])
    rest = wall_s - times.total_s
    return [*rows, (CPP, 1e3 * rest / duration_s, None, 100 * rest / wall_s)]


def cli_realtime_factor(checkout: Path, command: str, argv: list[str]) -> float:
    """The real-time factor `drake-carry COMMAND ARGV --json` reports, run from `checkout`
    (its own package first on the path; no `--quiet`, which older revisions lack, and no
    progress bar without a terminal)."""
    run = subprocess.run([sys.executable, "-m", "drake_carry.cli", command, *argv, "--json"],
                         cwd=checkout, capture_output=True, text=True)
    if run.returncode != 0:
        raise SystemExit(f"`drake-carry {command} {' '.join(argv)}` failed in {checkout}:\n"
                         f"{run.stderr.strip()[-2000:]}")
    return json.loads(run.stdout.strip().splitlines()[-1])["realtime_factor"]


def steal_s() -> float:
    """CPU time the hypervisor has taken from this machine since boot (s, all cores), from
    /proc/stat; 0 where it is not reported."""
    try:
        fields = Path("/proc/stat").read_text().splitlines()[0].split()
    except OSError:
        return 0.0
    return int(fields[8]) / os.sysconf("SC_CLK_TCK") if len(fields) > 8 else 0.0


def compare_with(revision: str, cases, repeat: int) -> None:
    """Each case untimed here and at `revision`, alternately `repeat` times each, as a
    Markdown table of median real-time factors (the range in brackets) and their ratio,
    with the CPU time stolen by the hypervisor meanwhile (it slows both alike)."""
    print(f"| scenario | real-time factor at `{revision}` | here | ratio of medians "
          f"| CPU stolen (s) |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as folder:
        baseline = Path(folder) / "baseline"
        subprocess.run(["git", "worktree", "add", "--detach", str(baseline), revision],
                       cwd=REPOSITORY, capture_output=True, check=True)
        try:
            for name, command, argv in cases:
                name_of = command.__name__.rsplit(".", 1)[-1]
                stolen = steal_s()
                factors: dict[Path, list[float]] = {baseline: [], REPOSITORY: []}
                for _ in range(repeat):
                    for checkout, values in factors.items():
                        values.append(cli_realtime_factor(checkout, name_of, argv))
                before, after = (statistics.median(v) for v in factors.values())
                ranges = [_median_range(v) for v in factors.values()]
                print(f"| `{name}` | {ranges[0]} | {ranges[1]} | {after / before:.2f} "
                      f"| {steal_s() - stolen:.1f} |", flush=True)
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(baseline)],
                           cwd=REPOSITORY, capture_output=True, check=False)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="stand and walk only")
    parser.add_argument("--baseline", metavar="REV",
                        help="compare untimed real-time factors with this git revision")
    parser.add_argument("--repeat", type=int, default=None,
                        help="untimed runs of each case by each side, alternated (medians; "
                             "1 by default, 3 with --baseline)")
    args = parser.parse_args(argv)
    cases = CASES[:2] if args.quick else CASES
    if args.baseline:
        compare_with(args.baseline, cases, max(1, args.repeat or 3))
        return
    ceiling = plant_alone_realtime_factor()
    print(f"The carry's plant alone (C++ PidController, no Python): real-time factor "
          f"{ceiling:.3f}, {1e3 / ceiling:.2f} ms a 1 ms step")
    summary = []
    for name, command, case_argv in cases:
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
        untimed: dict[bool, list[dict]] = {False: [], True: []}
        for _ in range(max(1, args.repeat or 1)):
            for own_process, reports in untimed.items():
                reports.append(run_case(command, case_argv, own_process))
        summary.append((name, rtf, untimed))
    print("\n| scenario | real-time factor (timed) | untimed, the QP in this process "
          "| untimed, the QP in its own | ratio of medians | its tick there (ms, median) |")
    print("|---|---|---|---|---|---|")
    print(f"| the carry's plant alone (no Python) | {ceiling:.3f} | | | | |")
    for name, rtf, untimed in summary:
        here, there = ([r["realtime_factor"] for r in untimed[side]] for side in (False, True))
        ticks = [r["wbc_ms_median"] for r in untimed[True] if "wbc_ms_median" in r]
        tick = f"{statistics.median(ticks):.3f}" if ticks else ""  # stand's and walk's reports
        print(f"| `{name}` | {rtf:.3f} | {_median_range(here)} | {_median_range(there)} "
              f"| {statistics.median(there) / statistics.median(here):.2f} | {tick} |")


def _median_range(values: list[float]) -> str:
    """`median (min-max)`, or the one value."""
    if len(values) == 1:
        return f"{values[0]:.3f}"
    return f"{statistics.median(values):.3f} ({min(values):.3f}-{max(values):.3f})"


if __name__ == "__main__":
    main()
