"""Holonomic table dynamics (paper Eq. 2) and their explicit-Euler discretisation.

State X = (x, y, theta, v_f, v_o, omega): world position and heading, velocities in
the table frame (forward, orthogonal, angular). Control U = (u_vf, u_vo, u_omega): in
the paper's model the derivatives of the three velocities. One step: X' = X + h f(X, U).

`coriolis` = kappa in [0, 1] (a model choice beyond the paper, `CostWeights.coriolis`):

    v_f' = u_vf + kappa omega v_o,    v_o' = u_vo - kappa omega v_f.

With kappa = 0 (the paper's) a table that turns at a constant frame velocity sweeps an
arc for no effort, its world velocity turning with it. With kappa = 1 (u_vf, u_vo) is
the table's acceleration in its own frame, the derivative of its world velocity: the
effort charged is the acceleration the carriers give the table, and a straight path
costs none however the table turns on it. In between, the velocity left alone turns
at (1 - kappa) omega. A step turns the frame velocity w = v_f + i v_o exactly,
w' = exp(-i h kappa omega) w + h (u_vf + i u_vo): Euler's (1 - i h kappa omega) w would
grow the speed by sqrt(1 + (h kappa omega)^2) a step, a free push that an optimiser
finds (it spins the table to speed it up). The poses and omega step as in the paper's
model. In the defects below, the exact turn is the Euler defect less the rotation
share rho = (exp(-i h kappa omega) - 1) w.
"""

from __future__ import annotations

import numpy as np
from numba import njit

STATE_SIZE = 6
CONTROL_SIZE = 3


def state_derivative(states: np.ndarray, controls: np.ndarray) -> np.ndarray:
    """f(X, U) for (..., 6) states and (..., 3) controls."""
    theta, v_f, v_o, omega = states[..., 2], states[..., 3], states[..., 4], states[..., 5]
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([c * v_f - s * v_o, s * v_f + c * v_o, omega,
                     controls[..., 0], controls[..., 1], controls[..., 2]], axis=-1)


def state_jacobian(states: np.ndarray) -> np.ndarray:
    """df/dX, shape (..., 6, 6)."""
    theta, v_f, v_o = states[..., 2], states[..., 3], states[..., 4]
    c, s = np.cos(theta), np.sin(theta)
    jac = np.zeros(states.shape[:-1] + (STATE_SIZE, STATE_SIZE))
    jac[..., 0, 2] = -s * v_f - c * v_o
    jac[..., 0, 3] = c
    jac[..., 0, 4] = -s
    jac[..., 1, 2] = c * v_f - s * v_o
    jac[..., 1, 3] = s
    jac[..., 1, 4] = c
    jac[..., 2, 5] = 1.0
    return jac


@njit(cache=True, inline="always")
def _step_into(out: np.ndarray, state: np.ndarray, control: np.ndarray, h: float,
               coriolis: float) -> None:
    """out = one step from `state`: X + h f(X, U) with the frame velocity turned exactly,
    w' = exp(-i h kappa omega) w + h (u_vf + i u_vo)."""
    x, y, theta, v_f, v_o, omega = state[0], state[1], state[2], state[3], state[4], state[5]
    c, s = np.cos(theta), np.sin(theta)
    turn = h * coriolis * omega
    c_turn, s_turn = np.cos(turn), np.sin(turn)
    out[0] = x + h * (c * v_f - s * v_o)
    out[1] = y + h * (s * v_f + c * v_o)
    out[2] = theta + h * omega
    out[3] = c_turn * v_f + s_turn * v_o + h * control[0]
    out[4] = c_turn * v_o - s_turn * v_f + h * control[1]
    out[5] = omega + h * control[2]


@njit(cache=True)
def rollout_compiled(start: np.ndarray, controls: np.ndarray, h: float, coriolis: float
                     ) -> np.ndarray:
    """`rollout`'s steps, one at a time (`_step_into`)."""
    states = np.empty((controls.shape[0] + 1, STATE_SIZE))
    states[0] = start
    for k in range(controls.shape[0]):
        _step_into(states[k + 1], states[k], controls[k], h, coriolis)
    return states


def rollout(start: np.ndarray, controls: np.ndarray, h: float, coriolis: float = 0.0
            ) -> np.ndarray:
    """States (len(controls) + 1, 6) from `start` under `controls` with steps `h`."""
    return rollout_compiled(np.asarray(start, dtype=float),
                            np.asarray(controls, dtype=float).reshape(-1, CONTROL_SIZE),
                            float(h), float(coriolis))


class _RotationShare:
    """The curvature of the rotation share rho = (exp(-i h r) - 1) w of the intervals'
    start states, r = kappa omega; with c = cos(h r), s = sin(h r):
    rho_f = (c - 1) v_f + s v_o, rho_o = (c - 1) v_o - s v_f, and
    A = -s v_f + c v_o = d rho_f / d(h r), B = -s v_o - c v_f = d rho_o / d(h r)."""

    def __init__(self, states: np.ndarray, h: np.ndarray, coriolis: float) -> None:
        self.kappa, self.h = coriolis, h
        v_f, v_o = states[:, 3], states[:, 4]
        self.rate = coriolis * states[:, 5]
        angle = h * self.rate
        self.c, self.s = np.cos(angle), np.sin(angle)
        self.a = -self.s * v_f + self.c * v_o
        self.b = -self.s * v_o - self.c * v_f

    def curvature(self, weights: np.ndarray) -> np.ndarray:
        """The Hessian of weights . rho over (v_f, v_o, omega, h), (N, 4, 4): over
        (v_f, v_o, r, h), then each r row and column times d r / d omega = kappa."""
        c, s, h, omega, a, b = self.c, self.s, self.h, self.rate, self.a, self.b
        l_f, l_o = weights[:, 0], weights[:, 1]
        hessian = np.zeros((len(c), 4, 4))
        # d/d(v_f, v_o) of d rho/d(omega, h): d(c - 1, s)/d(omega, h) = (-s, c) (h, omega)
        by_velocity = np.stack([l_f * -s + l_o * -c, l_f * c + l_o * -s], axis=-1)
        hessian[:, :2, 2] = hessian[:, 2, :2] = h[:, None] * by_velocity
        hessian[:, :2, 3] = hessian[:, 3, :2] = omega[:, None] * by_velocity
        # dA/d(h omega) = B, dB/d(h omega) = -A
        rotated = l_f * b - l_o * a
        hessian[:, 2, 2] = h * h * rotated
        hessian[:, 2, 3] = hessian[:, 3, 2] = l_f * a + l_o * b + h * omega * rotated
        hessian[:, 3, 3] = omega * omega * rotated
        hessian[:, 2, :] *= self.kappa
        hessian[:, :, 2] *= self.kappa
        return hessian


ROTATED = np.array([3, 4])           # v_f, v_o: the rows the exact turn changes
ROTATION_INPUTS = np.array([3, 4, 5])  # v_f, v_o, omega


@njit(cache=True)
def defects_compiled(states: np.ndarray, controls: np.ndarray, h: np.ndarray, coriolis: float
                     ) -> np.ndarray:
    """`defects` with h (N,): X[k+1] less the step from X[k] (`_step_into`)."""
    out = np.empty((controls.shape[0], STATE_SIZE))
    for k in range(controls.shape[0]):
        _step_into(out[k], states[k], controls[k], h[k], coriolis)
        for i in range(STATE_SIZE):
            out[k, i] = states[k + 1, i] - out[k, i]
    return out


@njit(cache=True)
def defect_jacobians_compiled(states: np.ndarray, controls: np.ndarray, h: np.ndarray,
                              coriolis: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """`defect_jacobian_blocks` with h (N,), without the identity d/dX[k+1]: d/dX[k]
    (N, 6, 6), d/dU[k] (N, 6, 3), d/dh (N, 6). The exact turn's rows (v_f, v_o) carry
    rho's derivatives: with c, s of the turn h kappa omega, A = -s v_f + c v_o and
    B = -s v_o - c v_f, d rho / d(v_f, v_o, omega) = [[c - 1, s, h kappa A],
    [-s, c - 1, h kappa B]] and d rho / dh = kappa omega (A, B)."""
    n = controls.shape[0]
    d_state = np.zeros((n, STATE_SIZE, STATE_SIZE))
    d_control = np.zeros((n, STATE_SIZE, CONTROL_SIZE))
    d_step = np.empty((n, STATE_SIZE))
    for k in range(n):
        theta, v_f, v_o, omega = states[k, 2], states[k, 3], states[k, 4], states[k, 5]
        hk, rate = h[k], coriolis * states[k, 5]
        c, s = np.cos(theta), np.sin(theta)
        c_turn, s_turn = np.cos(hk * rate), np.sin(hk * rate)
        a = -s_turn * v_f + c_turn * v_o
        b = -s_turn * v_o - c_turn * v_f
        for i in range(STATE_SIZE):
            d_state[k, i, i] = -1.0
        d_state[k, 0, 2] = -hk * (-s * v_f - c * v_o)
        d_state[k, 0, 3] = -hk * c
        d_state[k, 0, 4] = hk * s
        d_state[k, 1, 2] = -hk * (c * v_f - s * v_o)
        d_state[k, 1, 3] = -hk * s
        d_state[k, 1, 4] = -hk * c
        d_state[k, 2, 5] = -hk
        d_state[k, 3, 3] = -c_turn
        d_state[k, 3, 4] = -s_turn
        d_state[k, 3, 5] = -hk * coriolis * a
        d_state[k, 4, 3] = s_turn
        d_state[k, 4, 4] = -c_turn
        d_state[k, 4, 5] = -hk * coriolis * b
        for i in range(CONTROL_SIZE):
            d_control[k, 3 + i, i] = -hk
        d_step[k, 0] = -(c * v_f - s * v_o)
        d_step[k, 1] = -(s * v_f + c * v_o)
        d_step[k, 2] = -omega
        d_step[k, 3] = -controls[k, 0] - rate * a
        d_step[k, 4] = -controls[k, 1] - rate * b
        d_step[k, 5] = -controls[k, 2]
    return d_state, d_control, d_step


def _steps(h: np.ndarray | float, n: int) -> np.ndarray:
    return np.ascontiguousarray(np.broadcast_to(np.asarray(h, dtype=float), (n,)))


def defects(states: np.ndarray, controls: np.ndarray, h: np.ndarray | float,
            coriolis: float = 0.0) -> np.ndarray:
    """The step defects X[k+1] - step(X[k], U[k]), shape (N, 6); `h` scalar or (N,).
    Euler's X[k+1] - X[k] - h f(X[k], U[k]), less the rotation share when kappa > 0."""
    controls = np.asarray(controls, dtype=float)
    return defects_compiled(np.asarray(states, dtype=float), controls,
                            _steps(h, len(controls)), float(coriolis))


def defect_jacobian_blocks(states: np.ndarray, controls: np.ndarray, h: np.ndarray | float,
                           coriolis: float = 0.0
                           ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Jacobians of defect k w.r.t. X[k], X[k+1], U[k] and h: (N,6,6), (N,6,6), (N,6,3), (N,6)."""
    controls = np.asarray(controls, dtype=float)
    n = len(controls)
    d_state, d_control, d_step = defect_jacobians_compiled(
        np.asarray(states, dtype=float), controls, _steps(h, n), float(coriolis))
    return (d_state, np.broadcast_to(np.eye(STATE_SIZE), (n, STATE_SIZE, STATE_SIZE)),
            d_control, d_step)


def defect_curvature_blocks(states: np.ndarray, controls: np.ndarray, h: float,
                            multipliers: np.ndarray, coriolis: float = 0.0) -> np.ndarray:
    """Hessians of lambda_k . defect_k w.r.t. (X[k], U[k], h), shape (N, 10, 10)."""
    lam = np.asarray(multipliers).reshape(len(controls), STATE_SIZE)
    theta, v_f, v_o = states[:-1, 2], states[:-1, 3], states[:-1, 4]
    c, s = np.cos(theta), np.sin(theta)
    size = STATE_SIZE + CONTROL_SIZE + 1
    blocks = np.zeros((len(controls), size, size))
    blocks[:, 2, 2] = -h * (lam[:, 0] * (-c * v_f + s * v_o) + lam[:, 1] * (-s * v_f - c * v_o))
    blocks[:, 2, 3] = blocks[:, 3, 2] = -h * (-lam[:, 0] * s + lam[:, 1] * c)
    blocks[:, 2, 4] = blocks[:, 4, 2] = -h * (-lam[:, 0] * c - lam[:, 1] * s)
    cross_state = -np.einsum("ki,kij->kj", lam, state_jacobian(states[:-1]))
    blocks[:, :STATE_SIZE, -1] = blocks[:, -1, :STATE_SIZE] = cross_state
    blocks[:, STATE_SIZE:-1, -1] = blocks[:, -1, STATE_SIZE:-1] = -lam[:, 3:]
    if coriolis:
        share = _RotationShare(states[:-1], np.full(len(controls), h), coriolis)
        inputs = np.append(ROTATION_INPUTS, size - 1)
        blocks[np.ix_(np.arange(len(controls)), inputs, inputs)] -= share.curvature(
            lam[:, ROTATED])
    return blocks
