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

then X_0 = -P_0^{-1} p_0 and the dynamics forward: the same solution as the banded LU of
the step's KKT system (`collocation.BandedKkt`). Compiled (numba) for the table's sizes
(n = 6 states, m = 3 controls), which the compiler then knows: it unrolls the small
products, 41 us for the prediction's N = 99 against 107 us with the sizes read at run
time (2-core machine, min of 20 repeats).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from drake_carry.table_model.dynamics import CONTROL_SIZE, STATE_SIZE


@njit(cache=True, inline="always")
def _cholesky(A: np.ndarray, L: np.ndarray) -> bool:
    """L (lower) with L L' = A for a symmetric A whose upper triangle is read; False when A
    is not positive definite."""
    n = A.shape[0]
    for j in range(n):
        d = A[j, j]
        for k in range(j):
            d -= L[j, k] * L[j, k]
        if not d > 1e-300:
            return False
        L[j, j] = np.sqrt(d)
        for i in range(j + 1, n):
            total = A[j, i]
            for k in range(j):
                total -= L[i, k] * L[j, k]
            L[i, j] = total / L[j, j]
    return True


@njit(cache=True, inline="always")
def _cholesky_solve_in_place(L: np.ndarray, B: np.ndarray) -> None:
    """B <- (L L')^{-1} B, column by column."""
    n = L.shape[0]
    for c in range(B.shape[1]):
        for i in range(n):  # L y = b
            total = B[i, c]
            for k in range(i):
                total -= L[i, k] * B[k, c]
            B[i, c] = total / L[i, i]
        for i in range(n - 1, -1, -1):  # L' x = y
            total = B[i, c]
            for k in range(i + 1, n):
                total -= L[k, i] * B[k, c]
            B[i, c] = total / L[i, i]


@njit(cache=True)
def riccati_step(Q: np.ndarray, q: np.ndarray, R: np.ndarray, r: np.ndarray,
                 F: np.ndarray, G: np.ndarray, c: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, bool]:
    """(X (N+1, 6), U (N, 3), True) minimising the module's QP with the diagonals Q (N+1,
    6), R (N, 3), the gradients q (N+1, 6), r (N, 3) and the dynamics F (N, 6, 6), G (N,
    6, 3), c (N, 6); False when a stage's Q_uu or P_0 is not positive definite."""
    N, n, m = F.shape[0], STATE_SIZE, CONTROL_SIZE
    if F.shape[1] != n or F.shape[2] != n or G.shape[1] != n or G.shape[2] != m:
        raise ValueError("riccati_step: F must be (N, 6, 6) and G (N, 6, 3)")
    K, k_ff = np.empty((N, m, n)), np.empty((N, m))
    X, U = np.zeros((N + 1, n)), np.zeros((N, m))
    P, p = np.zeros((n, n)), q[N].copy()
    for i in range(n):
        P[i, i] = Q[N, i]
    PF, PG, Q_xx = np.empty((n, n)), np.empty((n, m)), np.empty((n, n))
    Q_uu, Q_ux, L = np.empty((m, m)), np.empty((m, n)), np.zeros((m, m))
    s, q_x, gains = np.empty(n), np.empty(n), np.empty((m, n + 1))
    for k in range(N - 1, -1, -1):
        Fk, Gk = F[k], G[k]
        for i in range(n):  # PF = P F, PG = P G, s = P c + p
            for j in range(n):
                total = 0.0
                for t in range(n):
                    total += P[i, t] * Fk[t, j]
                PF[i, j] = total
            for j in range(m):
                total = 0.0
                for t in range(n):
                    total += P[i, t] * Gk[t, j]
                PG[i, j] = total
            total = p[i]
            for t in range(n):
                total += P[i, t] * c[k, t]
            s[i] = total
        for i in range(n):  # Q_xx = Q_k + F' P F (upper triangle), q_x = q_k + F' s
            for j in range(i, n):
                total = 0.0
                for t in range(n):
                    total += Fk[t, i] * PF[t, j]
                Q_xx[i, j] = total
            Q_xx[i, i] += Q[k, i]
            total = q[k, i]
            for t in range(n):
                total += Fk[t, i] * s[t]
            q_x[i] = total
        for i in range(m):  # Q_uu (upper), Q_ux = G' P F, and -(Q_ux, q_u) to solve for
            for j in range(i, m):
                total = 0.0
                for t in range(n):
                    total += Gk[t, i] * PG[t, j]
                Q_uu[i, j] = total
            Q_uu[i, i] += R[k, i]
            for j in range(n):
                total = 0.0
                for t in range(n):
                    total += Gk[t, i] * PF[t, j]
                Q_ux[i, j] = total
                gains[i, j] = -total
            total = r[k, i]
            for t in range(n):
                total += Gk[t, i] * s[t]
            gains[i, n] = -total
        if not _cholesky(Q_uu, L):
            return X, U, False
        _cholesky_solve_in_place(L, gains)
        K[k], k_ff[k] = gains[:, :n], gains[:, n]
        for i in range(n):  # P = Q_xx + Q_ux' K, p = q_x + Q_ux' k_ff
            for j in range(i, n):
                total = Q_xx[i, j]
                for t in range(m):
                    total += Q_ux[t, i] * gains[t, j]
                P[i, j] = P[j, i] = total
            total = q_x[i]
            for t in range(m):
                total += Q_ux[t, i] * gains[t, n]
            p[i] = total
    L_0, start = np.zeros((n, n)), -p.reshape(n, 1)
    if not _cholesky(P, L_0):
        return X, U, False
    _cholesky_solve_in_place(L_0, start)
    X[0] = start[:, 0]
    for k in range(N):
        for i in range(m):
            total = k_ff[k, i]
            for j in range(n):
                total += K[k, i, j] * X[k, j]
            U[k, i] = total
        for i in range(n):
            total = c[k, i]
            for j in range(n):
                total += F[k, i, j] * X[k, j]
            for j in range(m):
                total += G[k, i, j] * U[k, j]
            X[k + 1, i] = total
    return X, U, True
