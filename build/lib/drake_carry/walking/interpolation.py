"""Polynomials between NMPC samples: swing-foot quintics and the lift profile.

(The CoM needs none: under constant jerk it is the LIPM's exact cubic, `lipm.step`.)
"""

from __future__ import annotations

import numpy as np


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

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(position, velocity, acceleration) at t."""
        s = min(max(t - self.t0, 0.0), self.duration)
        held = not (self.t0 <= t <= self.t0 + self.duration)
        powers = s ** np.arange(6)
        c = self.coefficients
        p = powers @ c
        v = np.arange(1, 6) * powers[:5] @ c[1:]
        a = np.arange(2, 6) * np.arange(1, 5) * powers[:4] @ c[2:]
        if held:
            v, a = np.zeros_like(v), np.zeros_like(a)
        return p, v, a


def lift_profile(t: float, liftoff: float, touchdown: float,
                 height: float) -> tuple[float, float, float]:
    """Swing-foot height (z, z_dot, z_ddot): 64 h s^3 (1 - s)^3 with s the swing
    fraction, so the apex is h at mid-swing and velocity and acceleration vanish at
    lift-off and touch-down."""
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
