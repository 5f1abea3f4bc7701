"""Cost weights of the table OC model: `alpha` (running) and `beta` (terminal)."""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from drake_carry.errors import BadInput
from drake_carry.files import atomic_write

PAPER_ALPHA = (3.01e-3, 6.03, 5.99, 8.63e-2, 1.00e-7)
PAPER_BETA = (9.98, 7.99, 14.99, 0.42)
# Fits shipped with the package (drake-carry ioc on the full shared data), by name.
FITTED_RESOURCES = {"fitted": "fitted_weights.json", "fitted-timed": "fitted_timed_weights.json",
                    "fitted-cv": "fitted_cv_weights.json"}
# The nested cross-validation that chose `fitted-cv`'s recipe, as `ioc --cv-out` wrote it.
CV_RECORD = "fitted_cv_record.json"


NO_EXTENSION = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
NO_REST = (0.0, 0.0)
MAX_REST_S = 5.0  # s: the longest rest a weight file may hold at either end
JERK_INDEX = 4         # in gamma
RETURN_TIME_INDEX = 5  # in gamma
GOAL_DISTANCE_INDEX = 6  # in gamma
FIRST_GAMMA_SIZE = 4   # weight files written before the jerk and return terms hold 4 values
# Every weight in the order alpha, beta, gamma, as reports name them.
WEIGHT_NAMES = ("a0 time", "a1 u_vf^2", "a2 u_vo^2", "a3 u_omega^2", "a4 psi^2",
                "b0 position", "b1 heading", "b2 speed", "b3 turn rate",
                "g0 goal dist^2", "g1 v_f^2", "g2 v_o^2", "g3 omega^2", "g4 jerk^2",
                "g5 return time", "g6 goal dist", "r0 start rest s", "r1 end rest s",
                "kappa coriolis", "lr return lateral")


@dataclass(frozen=True)
class CostWeights:
    """alpha = (a0 time, a1 u_vf^2, a2 u_vo^2, a3 u_omega^2, a4 psi^2);
    beta = (b0 position, b1 heading, b2 linear speed, b3 angular speed) at the end;
    gamma = running terms beyond the paper, zero in its model:
    (g0 squared distance to the goal, g1 v_f^2, g2 v_o^2, g3 omega^2, g4 jerk^2: the
    squared rate of change of the three controls, from and back to zero; g5: time's
    extra price on a return trip, a0 + g5 instead of a0; g6: the distance to the goal,
    not squared, |d|^2 / sqrt(|d|^2 + eps^2) with eps = `generation.GOAL_DISTANCE_EPSILON`);
    rest_s = (r0, r1), not costs but times: the rests (s) the table holds still before
    its optimal motion begins and after it ends, as the humans' mean paths do (zero in
    the paper's model); coriolis = kappa in [0, 1], not a cost either: how much of the
    table's turn its velocity does not follow for free, 0 in the paper's model (the
    controls are the derivatives of the frame velocities), 1 when they are the table's
    acceleration (see `dynamics`); return_lateral = lambda in (0, 1]: on a return trip
    the g6 goal distance is measured in the goal's frame with the lateral offset (across
    the goal's heading) times lambda, |(d_f, lambda d_o)|, so that the table closes the
    distance along the goal's heading first (1 in the paper's model and on forward
    trips: the plain distance; see `generation.goal_metric`)."""

    alpha: tuple[float, float, float, float, float]
    beta: tuple[float, float, float, float]
    gamma: tuple[float, float, float, float, float, float, float] = NO_EXTENSION
    rest_s: tuple[float, float] = NO_REST
    coriolis: float = 0.0
    return_lateral: float = 1.0

    def __post_init__(self) -> None:
        if len(self.alpha) != 5 or len(self.beta) != 4 or len(self.gamma) != len(NO_EXTENSION):
            raise BadInput(f"weights need 5 alpha, 4 beta and {len(NO_EXTENSION)} gamma values, "
                           f"got {len(self.alpha)}, {len(self.beta)} and {len(self.gamma)}")
        values = self.values
        if not all(isinstance(v, (int, float)) and math.isfinite(v) and v >= 0 for v in values):
            raise BadInput(f"weights must be finite non-negative numbers, got {values}")
        if len(self.rest_s) != 2 or max(self.rest_s) > MAX_REST_S:
            raise BadInput(f"rest_s must be two rests of 0 to {MAX_REST_S:g} s, got {self.rest_s}")
        if not self.coriolis <= 1.0:
            raise BadInput(f"coriolis must be a number from 0 to 1, got {self.coriolis}")
        if not 0.0 < self.return_lateral <= 1.0:
            raise BadInput(f"return_lateral must be a number above 0 and at most 1, "
                           f"got {self.return_lateral}")

    @property
    def values(self) -> tuple[float, ...]:
        """All the weights, then the rests, kappa and lambda, in `WEIGHT_NAMES` order."""
        return (*self.alpha, *self.beta, *self.gamma, *self.rest_s, self.coriolis,
                self.return_lateral)

    @property
    def extended(self) -> bool:
        """Whether any term beyond the paper's model is on."""
        return any(self.gamma)

    def as_dict(self) -> dict[str, list[float] | float]:
        """`alpha` and `beta`, `gamma` only when the extension is on, `rest_s` only when
        there are rests, `coriolis` only when nonzero, `return_lateral` only below 1."""
        content: dict[str, list[float] | float] = {"alpha": list(self.alpha),
                                                   "beta": list(self.beta)}
        if self.extended:
            content["gamma"] = list(self.gamma)
        if any(self.rest_s):
            content["rest_s"] = list(self.rest_s)
        if self.coriolis:
            content["coriolis"] = self.coriolis
        if self.return_lateral != 1.0:
            content["return_lateral"] = self.return_lateral
        return content

    def save(self, path: str | os.PathLike) -> None:
        """Write `{"alpha": [...], "beta": [...](, "gamma": [...], "rest_s": [...],
        "coriolis": kappa, "return_lateral": lambda)}` atomically."""
        with atomic_write(path) as stream:
            json.dump(self.as_dict(), stream, indent=2)
            stream.write("\n")


PAPER_WEIGHTS = CostWeights(PAPER_ALPHA, PAPER_BETA)


def weights_from_json(text: str, source: str) -> CostWeights:
    """Parse `{"alpha": [5 floats], "beta": [4 floats]}`, optionally with `"gamma": [7
    floats]` (the terms beyond the paper; from 4 floats on, the terms left out are off:
    older files), `"rest_s": [2 floats]`, `"coriolis": kappa` and `"return_lateral":
    lambda`; `source` names the text in errors."""
    try:
        content = json.loads(text)
    except json.JSONDecodeError as error:
        raise BadInput(f"{source}: malformed JSON ({error.msg} at line {error.lineno})") from None
    if not isinstance(content, dict):
        raise BadInput(f"{source}: expected an object with 'alpha' and 'beta'")
    for key in ("alpha", "beta"):
        if not isinstance(content.get(key), list):
            raise BadInput(f"{source}: field '{key}' missing or not a list")
    for key in ("gamma", "rest_s"):
        if not isinstance(content.get(key, []), list):
            raise BadInput(f"{source}: field '{key}' is not a list")
    try:
        alpha = tuple(float(v) for v in content["alpha"])
        beta = tuple(float(v) for v in content["beta"])
        gamma = tuple(float(v) for v in content.get("gamma", NO_EXTENSION))
        rest_s = tuple(float(v) for v in content.get("rest_s", NO_REST))
    except (TypeError, ValueError):
        raise BadInput(f"{source}: 'alpha', 'beta', 'gamma' and 'rest_s' must hold numbers"
                       ) from None
    if FIRST_GAMMA_SIZE <= len(gamma) < len(NO_EXTENSION):
        gamma = (*gamma, *NO_EXTENSION[len(gamma):])
    coriolis = _number(content, "coriolis", 0.0, "from 0 to 1", source)
    return_lateral = _number(content, "return_lateral", 1.0, "above 0 and at most 1", source)
    try:
        return CostWeights(alpha, beta, gamma, rest_s, coriolis, return_lateral)
    except BadInput as error:
        raise BadInput(f"{source}: {error}") from None


def _number(content: dict, key: str, default: float, bounds: str, source: str) -> float:
    """The number `content[key]` (`default` when absent), or BadInput naming it."""
    value = content.get(key, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise BadInput(f"{source}: '{key}' must be a number {bounds}, got {value!r}")
    return float(value)


def load_weights(spec: str) -> CostWeights:
    """`paper` (Eq. 5), `fitted` (the IOC fit of d_xy + d_theta shipped with the package),
    `fitted-timed` (the shipped fit that also matches speed and duration), `fitted-cv`
    (the shipped fit of the recipe a nested cross-validation chose) or a JSON file."""
    if spec == "paper":
        return PAPER_WEIGHTS
    if spec in FITTED_RESOURCES:
        name = FITTED_RESOURCES[spec]
        resource = resources.files("drake_carry.resources").joinpath(name)
        if not resource.is_file():
            raise BadInput(f"no '{spec}' weights ship with this version; use 'paper' or a file")
        return weights_from_json(resource.read_text(), f"package resource {name}")
    path = Path(spec)
    if not path.is_file():
        raise BadInput(f"--weights: '{spec}' is neither 'paper', "
                       f"{', '.join(repr(name) for name in FITTED_RESOURCES)} nor a JSON file")
    return weights_from_json(path.read_text(), str(path))


def shipped_cv_record() -> dict:
    """The nested cross-validation record shipped with `fitted-cv` (see `CV_RECORD`)."""
    resource = resources.files("drake_carry.resources").joinpath(CV_RECORD)
    if not resource.is_file():
        raise BadInput(f"no cross-validation record ({CV_RECORD}) ships with this version")
    return json.loads(resource.read_text())
