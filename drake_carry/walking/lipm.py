"""Linear inverted pendulum with piecewise-constant CoM jerk, one horizontal axis.

The state is x = (c, c_dot, c_ddot); over a period of constant jerk u the CoM is an
exact cubic in time, and the ZMP is z = c - (h / g) c_ddot.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from drake_carry.geometry import GRAVITY


def _coefficients(tau: float, derivative: int) -> tuple[np.ndarray, float]:
    """Coefficients (on the state, on the jerk) of the `derivative`-th time derivative
    of c at time `tau` after a sample, under constant jerk."""
    if derivative == 0:
        return np.array([1.0, tau, tau**2 / 2]), tau**3 / 6
    if derivative == 1:
        return np.array([0.0, 1.0, tau]), tau**2 / 2
    if derivative == 2:
        return np.array([0.0, 0.0, 1.0]), tau
    raise ValueError(f"derivative must be 0, 1 or 2, got {derivative}")


def zmp_coefficients(tau: float, com_height: float) -> tuple[np.ndarray, float]:
    """Coefficients (on the state, on the jerk) of the ZMP at `tau` after a sample."""
    (p, pu), (a, au) = _coefficients(tau, 0), _coefficients(tau, 2)
    k = com_height / GRAVITY
    return p - k * a, pu - k * au


@njit(cache=True)
def step(x: np.ndarray, jerk: np.ndarray, tau: float) -> np.ndarray:
    """The states (3, m) `tau` after the states x (3, m: c, c', c'' per column) under the
    constant jerks u (m,), float arrays: c + tau c' + tau^2/2 c'' + tau^3/6 u,
    c' + tau c'' + tau^2/2 u, c'' + tau u (compiled: the walking plan is sampled at 1 kHz)."""
    half_square, sixth_cube = tau * tau / 2, tau**3 / 6
    out = np.empty_like(x)
    for j in range(x.shape[1]):
        c, c_dot, c_ddot, u = x[0, j], x[1, j], x[2, j], jerk[j]
        out[0, j] = c + tau * c_dot + half_square * c_ddot + sixth_cube * u
        out[1, j] = c_dot + tau * c_ddot + half_square * u
        out[2, j] = c_ddot + tau * u
    return out


@njit(cache=True)
def integrate_jerks(x: np.ndarray, t0: float, jerks: np.ndarray, period: float,
                    t: float) -> np.ndarray:
    """The states (3, m) at t from the states x at t0 under the jerks (k, m), each held
    for one `period` from t0 on (`step` period by period, then the rest of the last;
    zero jerk past the last). Compiled."""
    k = 0
    while t - t0 > period + 1e-12 and k < len(jerks):
        x = step(x, jerks[k], period)
        t0, k = t0 + period, k + 1
    jerk = jerks[k] if k < len(jerks) else np.zeros(x.shape[1])
    return step(x, jerk, max(t - t0, 0.0))


class Preview:
    """Linear maps from (x0, U) to the states at the N + 1 samples of a horizon."""

    def __init__(self, period: float, horizon: int, com_height: float):
        self.period, self.horizon, self.com_height = period, horizon, com_height
        a = np.array([_coefficients(period, d)[0] for d in range(3)])
        b = np.array([_coefficients(period, d)[1] for d in range(3)])
        self.state_x = np.zeros((horizon + 1, 3, 3))
        self.state_u = np.zeros((horizon + 1, 3, horizon))
        self.state_x[0] = np.eye(3)
        for k in range(horizon):
            self.state_x[k + 1] = a @ self.state_x[k]
            self.state_u[k + 1] = a @ self.state_u[k]
            self.state_u[k + 1][:, k] += b

    def rows(self, k: int, tau: float, quantity: str) -> tuple[np.ndarray, np.ndarray]:
        """(row on x0, row on U) of `quantity` (pos, vel, acc, zmp) at t_k + tau."""
        if quantity == "zmp":
            cx, cu = zmp_coefficients(tau, self.com_height)
        else:
            cx, cu = _coefficients(tau, ("pos", "vel", "acc").index(quantity))
        row_u = cx @ self.state_u[k]
        row_u[k] += cu
        return cx @ self.state_x[k], row_u
