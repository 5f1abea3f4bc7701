"""Polynomials between NMPC samples: swing-foot quintics and the lift profile.

(The CoM needs none: under constant jerk it is the LIPM's exact cubic, `lipm.step`.)
"""

from __future__ import annotations

import numpy as np
from numba import njit


class Quintic:
    """A vector quintic on [t0, t1] from (p0, v0, a0) to (p1, 0, 0); held outside."""

    def __init__(self, t0: float, t1: float, p0, v0, a0, p1):
        self.t0, self.duration = t0, max(t1 - t0, 1e-6)
        d = self.duration
        p0, v0, a0, p1 = (np.asarray(x, dtype=float) for x in (p0, v0, a0, p1))
        # p(s) = sum c_i s^i on s = t - t0; the last three solve the end conditions.
        m = np.array([[d**3, d**4, d**5], [3 * d**2, 4 * d**3, 5 * d**4],
                      [6 * d, 12 * d**2, 20 * d**3]])
        rhs = np.array([p1 - (p0 + v0 * d + a0 * d**2 / 2), -(v0 + a0 * d), -a0])
        self.coefficients = np.vstack([p0, v0, a0 / 2, np.linalg.solve(m, rhs)])

    def __call__(self, t: float) -> np.ndarray:
        """(3, n): rows position, velocity and acceleration at t (`quintic_rows`)."""
        return quintic_rows(self.coefficients, t - self.t0, self.duration)


@njit(cache=True)
def quintic_rows(c: np.ndarray, s: float, duration: float) -> np.ndarray:
    """(3, n): rows p, v, a of p(s) = sum_i c_i s^i (c: (6, n)) at s clamped to
    [0, duration], with v and a zero outside it (held). Compiled, in loops."""
    held = not (0.0 <= s <= duration)
    s = min(max(s, 0.0), duration)
    n = c.shape[1]
    out = np.zeros((3, n))
    for k in range(n):
        p, v, a, power = 0.0, 0.0, 0.0, 1.0  # power = s^i
        for i in range(6):
            p += c[i, k] * power
            if i < 5:
                v += (i + 1) * c[i + 1, k] * power
            if i < 4:
                a += (i + 2) * (i + 1) * c[i + 2, k] * power
            power *= s
        out[0, k] = p
        if not held:
            out[1, k], out[2, k] = v, a
    return out


@njit(cache=True)
def lift_profile(t: float, liftoff: float, touchdown: float,
                 height: float) -> tuple[float, float, float]:
    """Swing-foot height (z, z_dot, z_ddot): 64 h s^3 (1 - s)^3 with s the swing
    fraction, so the apex is h at mid-swing and velocity and acceleration vanish at
    lift-off and touch-down. Compiled."""
    duration = touchdown - liftoff
    s = (t - liftoff) / duration
    if not 0.0 < s < 1.0:
        return 0.0, 0.0, 0.0
    # f(s) = s^3 - 3 s^4 + 3 s^5 - s^6 = s^3 (1 - s)^3
    f = s**3 - 3 * s**4 + 3 * s**5 - s**6
    df = 3 * s**2 - 12 * s**3 + 15 * s**4 - 6 * s**5
    ddf = 6 * s - 36 * s**2 + 60 * s**3 - 30 * s**4
    k = 64 * height
    return k * f, k * df / duration, k * ddf / duration**2


@njit(cache=True)
def settle_profile(t: float, duration: float, drop: float) -> tuple[float, float, float]:
    """A height offset (z, z_dot, z_ddot; m, m/s, m/s^2) that settles from `drop` at t = 0
    to 0 at t = `duration`: drop (1 - 10 s^3 + 15 s^4 - 6 s^5), s = t / duration, the
    quintic with zero velocity and acceleration at both ends. Compiled."""
    if drop == 0.0 or t >= duration:
        return 0.0, 0.0, 0.0
    s = max(t, 0.0) / duration
    f = 1.0 - 10 * s**3 + 15 * s**4 - 6 * s**5
    df = -30 * s**2 + 60 * s**3 - 30 * s**4
    ddf = -60 * s + 180 * s**2 - 120 * s**3
    return drop * f, drop * df / duration, drop * ddf / duration**2
