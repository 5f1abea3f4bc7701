"""Faults injected into a carry, and what each does while it is active.

A fault is `NAME@T`: `NAME` one of `FAULT_NAMES`, `T` its onset in seconds after the
carry phase started (the carry clock, `tau`). `FaultSizes` holds how big and how long
each is. Pure functions of plain numbers; `systems.FaultInjector` evaluates them on the
carry clock, `systems.DegradedPoseSensor` applies `pose_noise`.

    let-go             the human opens both hands at T and never grasps again
    let-go-one-hand    the same, its first (left) hand only
    stop               the human stops dead at T: its replayed carriage freezes there
    reverse            the human walks the carriage back from T: replay time 2T - tau
    shove-table        a horizontal force on the table's top centre, world +y, for shove_s
    push-robot         a horizontal force on TALOS's pelvis, world +y, for push_s
    heavier / lighter  from T, a weight of mass_change times the table's own added to
                       (taken off) its top centre: the table heavier (lighter) than the
                       load model TALOS's controller is told (its inertia unchanged)
    noisy-pose         from T, TALOS's table-pose measurement is a pose_rate_hz stream,
                       pose_delay_s late, with white noise of pose_noise_m, pose_noise_rad
    predictor-failure  the table predictor's solves fail for predictor_failure_s
    qp-failure         the whole-body QP's solves fail for qp_failure_s (its ticks)
"""

import dataclasses
import math

import numpy as np

from drake_carry.errors import require_nonnegative
from drake_carry.geometry import GRAVITY

FAULT_NAMES = ("let-go", "let-go-one-hand", "stop", "reverse", "shove-table", "push-robot",
               "heavier", "lighter", "noisy-pose", "predictor-failure", "qp-failure")
POSE_NOISE_SEED = 20260216  # the pose noise is a function of this and the sample's index


# Field types stay real types: the scenario YAML is loaded by pydrake's typed loader.
@dataclasses.dataclass
class FaultSizes:
    """How big and how long each fault is (the scenario's `fault_sizes:`)."""

    shove_force_n: float = 80.0
    shove_s: float = 0.3
    push_force_n: float = 60.0
    push_s: float = 0.2
    mass_change: float = 0.3         # of the table's mass (heavier, lighter)
    pose_noise_m: float = 0.005      # standard deviation, x and y
    pose_noise_rad: float = 0.01     # standard deviation, theta
    pose_delay_s: float = 0.03
    pose_rate_hz: float = 100.0      # a motion-capture stream's rate
    predictor_failure_s: float = 1.0
    qp_failure_s: float = 0.02       # 20 controller ticks

    def validate(self) -> "FaultSizes":
        """Raise ValueError naming the first size out of its range; returns self."""
        require_nonnegative(self, "fault_sizes", positive=("pose_rate_hz",))
        if not self.mass_change < 1:
            raise ValueError(f"fault_sizes.mass_change must be < 1 (a fraction of the "
                             f"table's mass), got {self.mass_change}")
        return self

    def duration_s(self, name: str) -> float:
        """How long fault `name` lasts (s); inf for those that last to the end."""
        return {"shove-table": self.shove_s, "push-robot": self.push_s,
                "predictor-failure": self.predictor_failure_s,
                "qp-failure": self.qp_failure_s}.get(name, math.inf)


@dataclasses.dataclass(frozen=True)
class Fault:
    """One fault: its name and its onset on the carry clock (s)."""

    name: str
    at_s: float

    @property
    def text(self) -> str:
        return f"{self.name}@{self.at_s:g}"


def parse_fault(text: str) -> Fault:
    """`NAME@T` as a Fault; ValueError naming what is wrong."""
    name, at, onset = str(text).partition("@")
    if name not in FAULT_NAMES:
        raise ValueError(f"fault {text!r}: the name must be one of {', '.join(FAULT_NAMES)}")
    try:
        at_s = float(onset) if at else math.nan
    except ValueError:
        at_s = math.nan
    if not (math.isfinite(at_s) and at_s >= 0):
        raise ValueError(f"fault {text!r}: give its onset as NAME@T, T >= 0 s after the "
                         f"carry starts (e.g. {name}@2.5)")
    return Fault(name, at_s)


def active(fault: Fault, tau: float, sizes: FaultSizes) -> bool:
    """Whether `fault` acts at carry time `tau` (s; nan before the carry)."""
    return fault.at_s <= tau < fault.at_s + sizes.duration_s(fault.name)


@dataclasses.dataclass(frozen=True)
class Effects:
    """What the active faults do at one instant."""

    human_holding: tuple[float, float]  # each human hand: 1 holding, 0 let go
    human_clock_s: float                # the human's time on its replayed carriage
    table_force_n: np.ndarray           # (3) world, at the table's top centre
    pelvis_force_n: np.ndarray          # (3) world, at TALOS's pelvis
    pose_degraded: bool
    predictor_failure: bool
    qp_failure: bool


def effects(faults: list[Fault], tau: float, replay_clock_s: float, table_mass_kg: float,
            sizes: FaultSizes) -> Effects:
    """The faults' effects at carry time `tau` (s, nan before the carry), the human's
    nominal clock being `replay_clock_s` (s): stop holds it at T, reverse plays it back,
    max(0, 2 T - tau), once tau > T."""
    now = [f for f in faults if active(f, tau, sizes)]
    names = {f.name for f in now}
    holding = (0.0 if names & {"let-go", "let-go-one-hand"} else 1.0,
               0.0 if "let-go" in names else 1.0)
    clock = replay_clock_s
    for fault in now:
        if fault.name == "stop":
            clock = min(clock, fault.at_s)
        elif fault.name == "reverse":
            clock = min(clock, max(0.0, 2.0 * fault.at_s - tau))
    weight = table_mass_kg * GRAVITY * sizes.mass_change
    table = np.array([0.0, sizes.shove_force_n if "shove-table" in names else 0.0,
                      -weight * (("heavier" in names) - ("lighter" in names))])
    pelvis = np.array([0.0, sizes.push_force_n if "push-robot" in names else 0.0, 0.0])
    return Effects(holding, clock, table, pelvis, "noisy-pose" in names,
                   "predictor-failure" in names, "qp-failure" in names)


def pose_noise(index: int, sizes: FaultSizes) -> np.ndarray:
    """The white noise (x, y m, theta rad) of the `index`-th sample of the degraded pose
    stream: normal, standard deviations (pose_noise_m, pose_noise_m, pose_noise_rad), the
    same for the same index in every run."""
    draw = np.random.default_rng((POSE_NOISE_SEED, int(index))).standard_normal(3)
    return draw * np.array([sizes.pose_noise_m, sizes.pose_noise_m, sizes.pose_noise_rad])
