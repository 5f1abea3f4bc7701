"""Running a built simulation: wall-clock timing, fall detection, logs and the replay."""

import dataclasses
import math
import os
import sys
import time
from typing import Callable, Sequence

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Context, EventStatus
from tqdm import tqdm

from drake_carry.scenarios.wiring import Simulation
from drake_carry.systems.walking_pattern_generator import WalkingPatternGenerator
from drake_carry.viz import replay

FALL_DROP_M = 0.3  # a pelvis this much below its start height has fallen
PROGRESS_STEP_S = 0.1  # simulated time between progress bar updates
BASE_Z = 6  # index of the pelvis height in TALOS's q = [qw qx qy qz x y z, joints]


@dataclasses.dataclass
class RunResult:
    """Logged signals at 1 kHz and summary timings of one simulation."""

    t: np.ndarray
    state: np.ndarray  # (nq + nv, n)
    status: np.ndarray  # (4, n): ok, failures, controller tick time s, relaxed ticks
    foot_fz: np.ndarray | None  # (2, n) vertical contact force on each foot, if logged
    signals: dict[str, np.ndarray]  # logged signals by name (walking references, table...)
    duration_s: float
    wall_s: float
    fell: bool
    html_bytes: int | None
    nmpc_cpu_s: tuple[float, ...] = ()  # CPU time of each NMPC iteration (NMPC walks)
    snapshots: dict[str, list] = dataclasses.field(default_factory=dict)  # (t, value) lists

    @property
    def realtime_factor(self) -> float:
        return self.duration_s / self.wall_s

    @property
    def pelvis_z(self) -> np.ndarray:
        return self.state[BASE_Z]

    @property
    def wbc_ms_median(self) -> float:
        return float(np.median(self.status[2, 1:]) * 1e3)

    @property
    def qp_failures(self) -> int:
        return int(self.status[1, -1])

    @property
    def qp_relaxed_ticks(self) -> int:
        """Ticks the controller solved only without its joints' position-limit bounds."""
        return int(self.status[3, -1])


def _monitor(sim: Simulation, bar: tqdm | None) -> Callable | None:
    """The simulator's per-step monitor: stops when `sim.finished`, moves the progress bar
    (every 0.1 simulated s). None if there is nothing to do."""
    if sim.finished is None and bar is None:
        return None

    def monitor(context) -> EventStatus:
        if bar is not None and context.get_time() - bar.n >= PROGRESS_STEP_S - 1e-9:
            bar.update(context.get_time() - bar.n)
        if sim.finished is not None and sim.finished(context):
            return EventStatus.ReachedTermination(sim.diagram, "the walk is over")
        return EventStatus.DidNothing()
    return monitor


def _progress_bar(duration: float, progress: bool) -> tqdm | None:
    """A bar over simulated time, on stderr, only if asked and stderr is a terminal."""
    if not (progress and sys.stderr.isatty()):
        return None
    return tqdm(total=round(duration, 1), unit="sim s", file=sys.stderr, leave=False,
                bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} sim s [{elapsed}<{remaining}]")


View = Callable[[dict[str, np.ndarray]], tuple[Sequence[float], Sequence[float]]]


def path_view(key: str) -> View:
    """A replay camera beside the path of the logged signal `key` (x, y first), from its
    first to its last sample (`replay.side_view`)."""
    def view(signals: dict[str, np.ndarray]):
        xy = signals[key][:2]
        return replay.side_view(xy[:, 0], xy[:, -1])
    return view


def _default_view(signals: dict[str, np.ndarray]):
    """TALOS at the origin, from the front left."""
    return [1.8, -1.8, 1.3], [0.0, 0.0, 0.75]


def run(sim: Simulation, duration: float, html: str | None = None, view: View | None = None,
        progress: bool = False,
        overlays: Callable[[Simulation, RunResult], None] | None = None) -> RunResult:
    """Simulate `duration` seconds (or until `sim.finished`) from the half-sitting default;
    write the replay if asked, its camera (position, target) from `view` of the logged
    signals, after `overlays` has drawn into its recording. `progress`: a progress bar on
    a terminal. The controller's second process, if it has one, is stopped at the end (a
    later run of `sim` solves in this process, with the same numbers)."""
    simulator = Simulator(sim.diagram)
    bar = _progress_bar(duration, progress)
    monitor = _monitor(sim, bar)
    if monitor is not None:
        simulator.set_monitor(monitor)
    start_recording(sim)
    simulator.Initialize()
    start = time.perf_counter()
    try:
        simulator.AdvanceTo(duration)
    finally:
        if sim.controller.process is not None:
            sim.controller.process.close()
        if bar is not None:
            bar.update(simulator.get_context().get_time() - bar.n)
            bar.refresh()  # drawn at its end even within tqdm's minimum redraw interval
            bar.close()
    result = result_of(sim, simulator.get_context(), time.perf_counter() - start)
    if html is not None:
        if overlays is not None:
            overlays(sim, result)
        result.html_bytes = write_replay(sim, result, html, view)
    return result


def start_recording(sim: Simulation) -> None:
    """Record the replay's frames from now on (if the Diagram was built with a recorder)."""
    if sim.meshcat is not None:
        replay.start(sim.meshcat)


def result_of(sim: Simulation, context: Context, wall_s: float = math.nan) -> RunResult:
    """The logs of a simulation of `sim` that has reached `context` (the root context),
    and whether TALOS fell; `wall_s`: the wall time it took, if measured."""
    state_log = sim.state_log.FindLog(context)
    state = state_log.data()
    return RunResult(
        t=state_log.sample_times(),
        state=state,
        status=sim.status_log.FindLog(context).data(),
        foot_fz=None if sim.foot_force_log is None else sim.foot_force_log.FindLog(context).data(),
        signals={name: log.FindLog(context).data() for name, log in sim.signal_logs.items()},
        duration_s=context.get_time(),
        wall_s=wall_s,
        fell=bool(state[BASE_Z].min() < state[BASE_Z, 0] - FALL_DROP_M),
        html_bytes=None,
        nmpc_cpu_s=_nmpc_cpu_s(sim, context),
        snapshots={name: recorder.snapshots(context) for name, recorder in sim.snapshots.items()},
    )


def _nmpc_cpu_s(sim: Simulation, context: Context) -> tuple[float, ...]:
    """The NMPC iterations' CPU seconds, from the generator's context (none for the
    stand-in walker)."""
    if not isinstance(sim.generator, WalkingPatternGenerator):
        return ()
    return sim.generator.nmpc_times(sim.generator.GetMyContextFromRoot(context)).cpu_s


def write_replay(sim: Simulation, result: RunResult, path: str | os.PathLike,
                 view: View | None = None) -> int:
    """Write the recorded replay as one HTML file, its camera from `view` of the logged
    signals (default: TALOS's start from the front left); returns its size in bytes."""
    if sim.meshcat is None:
        raise ValueError("the Diagram was built without a replay recorder (html=False)")
    camera, target = (view or _default_view)(result.signals)
    return replay.write_replay(sim.meshcat, path, camera, target)






