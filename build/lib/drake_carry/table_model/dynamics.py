"""Holonomic table dynamics (paper Eq. 2) and their explicit-Euler discretisation.

State X = (x, y, theta, v_f, v_o, omega): world position and heading, velocities in
the table frame (forward, orthogonal, angular). Control U = (u_vf, u_vo, u_omega): the
derivatives of the three velocities. One step: X' = X + h f(X, U).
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


def rollout(start: np.ndarray, controls: np.ndarray, h: float) -> np.ndarray:
    """States (len(controls) + 1, 6) from `start` under `controls` with Euler steps `h`."""
    controls = np.asarray(controls, dtype=float)
    # The velocities do not depend on the poses: integrate them at once, then the poses.
    velocities = np.asarray(start[3:], dtype=float) + h * np.vstack(
        [np.zeros(CONTROL_SIZE), np.cumsum(controls, axis=0)])
    theta = start[2] + h * np.concatenate([[0.0], np.cumsum(velocities[:-1, 2])])
    c, s = np.cos(theta[:-1]), np.sin(theta[:-1])
    v_f, v_o = velocities[:-1, 0], velocities[:-1, 1]
    x = start[0] + h * np.concatenate([[0.0], np.cumsum(c * v_f - s * v_o)])
    y = start[1] + h * np.concatenate([[0.0], np.cumsum(s * v_f + c * v_o)])
    return np.column_stack([x, y, theta, velocities])


def defects(states: np.ndarray, controls: np.ndarray, h: np.ndarray | float) -> np.ndarray:
    """Euler defects X[k+1] - X[k] - h f(X[k], U[k]), shape (N, 6); `h` scalar or (N,)."""
    h = np.broadcast_to(np.asarray(h, dtype=float), (len(controls),))
    return states[1:] - states[:-1] - h[:, None] * state_derivative(states[:-1], controls)


def defect_jacobian_blocks(states: np.ndarray, controls: np.ndarray, h: np.ndarray | float
                           ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Jacobians of defect k w.r.t. X[k], X[k+1], U[k] and h: (N,6,6), (N,6,6), (N,6,3), (N,6)."""
    n = len(controls)
    h = np.broadcast_to(np.asarray(h, dtype=float), (n,))
    d_state = -np.eye(STATE_SIZE) - h[:, None, None] * state_jacobian(states[:-1])
    d_next = np.broadcast_to(np.eye(STATE_SIZE), (n, STATE_SIZE, STATE_SIZE))
    d_control = np.zeros((n, STATE_SIZE, CONTROL_SIZE))
    d_control[:, 3:, :] = -h[:, None, None] * np.eye(CONTROL_SIZE)
    d_step = -state_derivative(states[:-1], controls)
    return d_state, d_next, d_control, d_step


def defect_curvature_blocks(states: np.ndarray, controls: np.ndarray, h: float,
                            multipliers: np.ndarray) -> np.ndarray:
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
    return blocks
