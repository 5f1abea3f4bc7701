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


def _velocities(start: np.ndarray, controls: np.ndarray, h: float, coriolis: float
                ) -> np.ndarray:
    """(v_f, v_o, omega) at every node, (len(controls) + 1, 3)."""
    velocities = np.asarray(start[3:], dtype=float) + h * np.vstack(
        [np.zeros(CONTROL_SIZE), np.cumsum(controls, axis=0)])
    if coriolis:  # omega as in the paper's model; w' = exp(-i h kappa omega) w + h u
        turns = np.exp(-1j * h * coriolis * velocities[:-1, 2])
        pushes = h * (controls[:, 0] + 1j * controls[:, 1])
        w = complex(start[3], start[4])
        for k in range(len(controls)):
            w = turns[k] * w + pushes[k]
            velocities[k + 1, :2] = w.real, w.imag
    return velocities


def rollout(start: np.ndarray, controls: np.ndarray, h: float, coriolis: float = 0.0
            ) -> np.ndarray:
    """States (len(controls) + 1, 6) from `start` under `controls` with steps `h`."""
    controls = np.asarray(controls, dtype=float)
    # The velocities do not depend on the poses: integrate them first, then the poses.
    velocities = _velocities(start, controls, h, coriolis)
    theta = start[2] + h * np.concatenate([[0.0], np.cumsum(velocities[:-1, 2])])
    c, s = np.cos(theta[:-1]), np.sin(theta[:-1])
    v_f, v_o = velocities[:-1, 0], velocities[:-1, 1]
    x = start[0] + h * np.concatenate([[0.0], np.cumsum(c * v_f - s * v_o)])
    y = start[1] + h * np.concatenate([[0.0], np.cumsum(s * v_f + c * v_o)])
    return np.column_stack([x, y, theta, velocities])


class _RotationShare:
    """rho = (exp(-i h r) - 1) w of the intervals' start states, r = kappa omega, as
    (rho_f, rho_o), and its derivatives; with c = cos(h r), s = sin(h r):
    rho_f = (c - 1) v_f + s v_o, rho_o = (c - 1) v_o - s v_f, and
    A = -s v_f + c v_o = d rho_f / d(h r), B = -s v_o - c v_f = d rho_o / d(h r)."""

    def __init__(self, states: np.ndarray, h: np.ndarray, coriolis: float) -> None:
        self.kappa = coriolis
        self.v_f, self.v_o, self.h = states[:, 3], states[:, 4], h
        self.rate = coriolis * states[:, 5]
        angle = h * self.rate
        self.c, self.s = np.cos(angle), np.sin(angle)
        self.values = np.stack([(self.c - 1) * self.v_f + self.s * self.v_o,
                                (self.c - 1) * self.v_o - self.s * self.v_f], axis=-1)
        self.a = -self.s * self.v_f + self.c * self.v_o
        self.b = -self.s * self.v_o - self.c * self.v_f

    def state_jacobian(self) -> np.ndarray:
        """d(rho_f, rho_o) / d(v_f, v_o, omega), (N, 2, 3)."""
        c, s, h = self.c, self.s, self.h * self.kappa
        return np.stack([np.stack([c - 1, s, h * self.a], axis=-1),
                         np.stack([-s, c - 1, h * self.b], axis=-1)], axis=1)

    def step_derivative(self) -> np.ndarray:
        """d(rho_f, rho_o) / dh, (N, 2)."""
        return self.rate[:, None] * np.stack([self.a, self.b], axis=-1)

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


def defects(states: np.ndarray, controls: np.ndarray, h: np.ndarray | float,
            coriolis: float = 0.0) -> np.ndarray:
    """The step defects X[k+1] - step(X[k], U[k]), shape (N, 6); `h` scalar or (N,).
    Euler's X[k+1] - X[k] - h f(X[k], U[k]), less the rotation share when kappa > 0."""
    h = np.broadcast_to(np.asarray(h, dtype=float), (len(controls),))
    euler = states[1:] - states[:-1] - h[:, None] * state_derivative(states[:-1], controls)
    if coriolis:
        euler[:, ROTATED] -= _RotationShare(states[:-1], h, coriolis).values
    return euler


def defect_jacobian_blocks(states: np.ndarray, controls: np.ndarray, h: np.ndarray | float,
                           coriolis: float = 0.0
                           ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Jacobians of defect k w.r.t. X[k], X[k+1], U[k] and h: (N,6,6), (N,6,6), (N,6,3), (N,6)."""
    n = len(controls)
    h = np.broadcast_to(np.asarray(h, dtype=float), (n,))
    d_state = -np.eye(STATE_SIZE) - h[:, None, None] * state_jacobian(states[:-1])
    d_next = np.broadcast_to(np.eye(STATE_SIZE), (n, STATE_SIZE, STATE_SIZE))
    d_control = np.zeros((n, STATE_SIZE, CONTROL_SIZE))
    d_control[:, 3:, :] = -h[:, None, None] * np.eye(CONTROL_SIZE)
    d_step = -state_derivative(states[:-1], controls)
    if coriolis:
        share = _RotationShare(states[:-1], h, coriolis)
        d_state[np.ix_(np.arange(n), ROTATED, ROTATION_INPUTS)] -= share.state_jacobian()
        d_step[:, ROTATED] -= share.step_derivative()
    return d_state, d_next, d_control, d_step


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
