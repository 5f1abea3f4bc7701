"""The Gauss-Newton step's QP solved stage by stage (a backward Riccati recursion).

The step QP of `collocation.CollocationGaussNewton` over the states X[0..N] and controls
U[0..N-1], with a diagonal Hessian and the linearised Euler defects

    min  sum_k (X_k' Q_k X_k / 2 + q_k' X_k) + sum_k (U_k' R_k U_k / 2 + r_k' U_k)
    s.t. X[k+1] = F_k X_k + G_k U_k + c_k,   F_k = -dD/dX_k,  G_k = -dD/dU_k,
         c_k = b_k (the defects' right-hand side; dD/dX[k+1] = I),

with X_0 free. The cost-to-go from stage k is V_k(X) = X' P_k X / 2 + p_k' X, from
P_N = Q_N, p_N = q_N backward:

    Q_xx = Q_k + F' P F,  Q_uu = R_k + G' P G,  Q_ux = G' P F,
    s = P c + p,  q_x = q_k + F' s,  q_u = r_k + G' s,
    U_k = K X_k + k_ff with Q_uu [K, k_ff] = -[Q_ux, q_u],
    P_k = Q_xx + Q_ux' K,  p_k = q_x + Q_ux' k_ff,

then X_0 = -P_0^{-1} p_0 and the dynamics forward. O(N) small dense products: the same
solution as the banded LU of the step's KKT system (`collocation.BandedKkt`), in a third
of its time. Compiled (numba).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _cholesky_solve(A: np.ndarray, B: np.ndarray) -> tuple[np.ndarray, bool]:
    """X with A X = B for a symmetric A (n, n) and B (n, m), by Cholesky; False (and X
    zero) when A is not positive definite."""
    n = A.shape[0]
    L = np.zeros((n, n))
    for j in range(n):
        d = A[j, j]
        for k in range(j):
            d -= L[j, k] * L[j, k]
        if not d > 1e-300:
            return np.zeros(B.shape), False
        L[j, j] = np.sqrt(d)
        for i in range(j + 1, n):
            s = A[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            L[i, j] = s / L[j, j]
    X = B.copy()
    for c in range(B.shape[1]):
        for i in range(n):  # L y = b
            s = X[i, c]
            for k in range(i):
                s -= L[i, k] * X[k, c]
            X[i, c] = s / L[i, i]
        for i in range(n - 1, -1, -1):  # L' x = y
            s = X[i, c]
            for k in range(i + 1, n):
                s -= L[k, i] * X[k, c]
            X[i, c] = s / L[i, i]
    return X, True


@njit(cache=True)
def _product(out: np.ndarray, A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """out = A B of small matrices in loops (a BLAS call costs more at this size; A may be
    a transposed view); returns out."""
    for i in range(A.shape[0]):
        for j in range(B.shape[1]):
            total = 0.0
            for k in range(A.shape[1]):
                total += A[i, k] * B[k, j]
            out[i, j] = total
    return out


@njit(cache=True)
def _apply(out: np.ndarray, A: np.ndarray, x: np.ndarray) -> np.ndarray:
    """out = A x in loops (A may be a transposed view); returns out."""
    for i in range(A.shape[0]):
        total = 0.0
        for k in range(A.shape[1]):
            total += A[i, k] * x[k]
        out[i] = total
    return out


@njit(cache=True)
def riccati_step(Q: np.ndarray, q: np.ndarray, R: np.ndarray, r: np.ndarray,
                 F: np.ndarray, G: np.ndarray, c: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, bool]:
    """(X (N+1, n), U (N, m), True) minimising the module's QP with the diagonals Q (N+1,
    n), R (N, m), the gradients q (N+1, n), r (N, m) and the dynamics F (N, n, n), G (N,
    n, m), c (N, n); False when a stage's Q_uu or P_0 is not positive definite."""
    N, n, m = F.shape[0], F.shape[1], G.shape[2]
    K, k_ff = np.empty((N, m, n)), np.empty((N, m))
    X, U = np.zeros((N + 1, n)), np.zeros((N, m))
    P, p = np.diag(Q[N]), q[N].copy()
    PF, PG, Q_xx = np.empty((n, n)), np.empty((n, m)), np.empty((n, n))
    Q_uu, Q_ux, correction = np.empty((m, m)), np.empty((m, n)), np.empty((n, n))
    s, q_x, q_u, right = np.empty(n), np.empty(n), np.empty(m), np.empty((m, n + 1))
    for k in range(N - 1, -1, -1):
        Fk, Gk = F[k], G[k]
        _product(PF, P, Fk)
        _product(PG, P, Gk)
        _product(Q_xx, Fk.T, PF)
        _product(Q_uu, Gk.T, PG)
        _product(Q_ux, Gk.T, PF)
        _apply(s, P, c[k])
        s += p
        _apply(q_x, Fk.T, s)
        _apply(q_u, Gk.T, s)
        q_x += q[k]
        q_u += r[k]
        for i in range(n):
            Q_xx[i, i] += Q[k, i]
        for i in range(m):
            Q_uu[i, i] += R[k, i]
        right[:, :n] = -Q_ux
        right[:, n] = -q_u
        gains, ok = _cholesky_solve(Q_uu, right)
        if not ok:
            return X, U, False
        K[k], k_ff[k] = gains[:, :n], gains[:, n]
        _product(correction, Q_ux.T, K[k])
        for i in range(n):
            for j in range(n):
                P[i, j] = 0.5 * (Q_xx[i, j] + correction[i, j] + Q_xx[j, i] + correction[j, i])
        _apply(p, Q_ux.T, k_ff[k])
        p += q_x
    start, ok = _cholesky_solve(P, -p.reshape(n, 1))
    if not ok:
        return X, U, False
    X[0] = start[:, 0]
    move, push = np.empty(n), np.empty(n)
    for k in range(N):
        _apply(U[k], K[k], X[k])
        U[k] += k_ff[k]
        _apply(move, F[k], X[k])
        _apply(push, G[k], U[k])
        X[k + 1] = move + push + c[k]
    return X, U, True
