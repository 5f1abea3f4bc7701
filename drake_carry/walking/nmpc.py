"""One NMPC iteration after Naveau et al. (RA-L 2017), as two QPs built once.

The problem is nonlinear only through the footstep yaws, which rotate the ZMP and
reachability constraints. We solve the orientations first, then the positions: (1) a
small QP for the yaws of the free footsteps (track the reference heading, limit the
yaw change per step); it does not depend on the positions, so solving it first loses
nothing of its own optimum; (2) with those yaws fixed the rest is exactly convex (no
linearisation error, no SQP iterations): a QP in the CoM jerks (x, y over the horizon)
and the footstep positions: velocity and position tracking, ZMP centring, jerk and
footstep regularisation (toward the reference at each step's mid-stance); ZMP inside
the support polygon at several points per period, footsteps inside the reachability
box. Both QPs are dense and solved exactly by daqp (the default); their constant cost
terms are built once, the ZMP-polygon and reach rows by compiled loops. With
`solver: osqp` they go to OSQP through two programs built once, whose coefficients each
iteration updates in place, warm-started from the shifted previous solution, which the
caller keeps (`NmpcResult.warm_start`, passed back to the next `solve`; the walking
pattern generator keeps it in its Drake Context): the programs are only a workspace,
re-set in full by every solve. Footsteps landing within the next period are frozen. A terminal
constraint keeps the capture point at the horizon end `capture_margin_m` inside the
support polygon then, so that the next iteration stays feasible.

ZMP polygon: a single sole in single support. In double support the ZMP is kept in
c(s) + K, with c(s) the centre blended from the old to the new sole by the phase
fraction s and K the intersection of the two sole rectangles centred at the origin:
a linear inner approximation of the convex hull of the two soles.
"""

from __future__ import annotations

import contextlib
import ctypes
import dataclasses
import math
import os
import sys
import time

import daqp
import numpy as np
from numba import njit
from pydrake.solvers import ClarabelSolver, MathematicalProgram, OsqpSolver, SolverOptions

from drake_carry.geometry import GRAVITY
from drake_carry.walking.config import WalkingConfig
from drake_carry.walking.footsteps import Footstep, step_offset
from drake_carry.walking.gait import Gait
from drake_carry.walking.lipm import Preview
from drake_carry.walking.reference_paths import ReferencePath

_INF = math.inf
_DAQP_EQUALITY = 5  # daqp's sense flag of a row (or bound) held at equality
_REACH_FLAG_TOL = 1e-3
_REACH_INSET_M = 2e-4  # OSQP's tolerance is 1e-4: keep the box's faces strict
_DEVNULL_FD = os.open(os.devnull, os.O_WRONLY)
_LIBC = ctypes.CDLL(None)


@dataclasses.dataclass
class NmpcResult:
    """Jerks (N, 2) over the horizon, the free footsteps (from step `first_free`), the
    iteration's wall-clock and CPU times, and (when ok) the positions QP's solution: the
    next iteration's warm start, as `(first_free, solution)`."""

    ok: bool
    jerk: np.ndarray
    first_free: int
    footsteps: list[Footstep]
    solve_time_s: float
    cpu_time_s: float
    solution: np.ndarray | None = None

    @property
    def warm_start(self) -> tuple[int, np.ndarray] | None:
        """What to pass as the next `solve`'s `warm_start` (None after a failure)."""
        return (self.first_free, self.solution) if self.ok else None


@contextlib.contextmanager
def _silenced_stdout():
    """Drop C-level stdout (file descriptor 1, of the whole process) for one solve.

    Why: OSQP 1.x's polishing step prints "Polishing not needed - no active set
    detected at optimal point" with a bare `c_print` whenever no constraint is active
    at the optimum (121 times in the ~580 solves of a 3 m straight `fast` plan).
    `verbose=0` does not guard that print and no OSQP setting does; the only option
    that stops it, `polishing=0`, also changes the solutions (polishing refines them
    whenever constraints are active), so it is not an option. The notice is written
    below Python's `sys.stdout`, hence the file-descriptor redirection; two `dup2`
    cost microseconds against a millisecond solve. Anything else the process writes
    to fd 1 during the solve (another thread) is dropped too. Python's buffer is
    flushed before, C's stdio buffer before fd 1 is restored (a notice buffered by a
    pipe would otherwise reach the real stdout later, e.g. before `--json`'s line)."""
    sys.stdout.flush()
    saved = os.dup(1)
    os.dup2(_DEVNULL_FD, 1)
    try:
        yield
    finally:
        _LIBC.fflush(None)
        os.dup2(saved, 1)
        os.close(saved)


class WalkingNmpc:
    """The NMPC of one configuration and gait; call `solve` once per period.
    `fixed_footsteps` (step index -> Footstep) pins those steps instead of planning them."""

    def __init__(self, config: WalkingConfig, gait: Gait,
                 fixed_footsteps: dict[int, Footstep] | None = None):
        self.config, self.gait = config, gait
        self.fixed = fixed_footsteps or {}
        n, t = config.horizon, config.period_s
        self.n = n
        self.nf = math.ceil(n * t / config.step_duration_s) + 1
        self.preview = Preview(t, n, config.com_height_m)
        m = config.zmp_checks_per_period
        # ZMP checks at m points per period, then the capture point at the horizon end.
        self.check_k = np.append(np.repeat(np.arange(n), m), n - 1)
        self.check_tau = np.append(np.tile(t * np.arange(1, m + 1) / m, n), t)
        self.zmp_x, self.zmp_u = self._rows(self.check_k[:-1], self.check_tau[:-1], "zmp")
        omega = math.sqrt(config.com_height_m / GRAVITY)
        (px, pu), (vx, vu) = (self.preview.rows(n - 1, t, q) for q in ("pos", "vel"))
        self.zmp_x = np.vstack([self.zmp_x, px + omega * vx])
        self.zmp_u = np.vstack([self.zmp_u, pu + omega * vu])
        samples = np.arange(n)
        self.vel_x, self.vel_u = self._rows(samples, np.full(n, t), "vel")
        self.pos_x, self.pos_u = self._rows(samples, np.full(n, t), "pos")
        self.sample_checks = np.arange(m - 1, n * m, m)  # checks at the samples
        self.check_offsets = self.check_k * t + self.check_tau
        self.sample_offsets = (samples + 1) * t
        self._build_cost_constants()
        self._build_programs()

    def _build_cost_constants(self) -> None:
        """The cost's parts that do not change between iterations: the yaw QP's Hessian,
        and, on one axis's (U, F), the Hessian of the velocity, position and jerk terms
        with the maps 2 w R' of those terms' residuals to the gradient."""
        c, n, nf = self.config, self.n, self.nf
        self.yaw_diff = np.eye(nf) - np.eye(nf, k=-1)
        self.yaw_hessian = 2 * (c.w_yaw * np.eye(nf)
                                + c.w_yaw_smooth * self.yaw_diff.T @ self.yaw_diff)
        zero_f = np.zeros((n, nf))
        terms = ((c.w_velocity, np.hstack([self.vel_u, zero_f])),
                 (c.w_position, np.hstack([self.pos_u, zero_f])),
                 (c.w_jerk, np.hstack([np.eye(n), zero_f])))
        self.tracking_hessian = sum(2 * w * rows.T @ rows for w, rows in terms)
        self.velocity_gradient, self.position_gradient = (2 * w * rows.T for w, rows in terms[:2])

    def _rows(self, ks, taus, quantity):
        rows = [self.preview.rows(int(k), float(tau), quantity) for k, tau in zip(ks, taus)]
        return np.array([r[0] for r in rows]), np.array([r[1] for r in rows])

    # -- programs -------------------------------------------------------------------

    def _build_programs(self) -> None:
        n, nf = self.n, self.nf
        self.yaw_prog = MathematicalProgram()
        self.yaw_vars = self.yaw_prog.NewContinuousVariables(nf, "yaw")
        self.yaw_cost = self.yaw_prog.AddQuadraticCost(
            np.eye(nf), np.zeros(nf), self.yaw_vars, is_convex=True).evaluator()
        self.yaw_limit = self.yaw_prog.AddLinearConstraint(
            self.yaw_diff, -np.ones(nf), np.ones(nf), self.yaw_vars).evaluator()
        self.yaw_pin = self.yaw_prog.AddBoundingBoxConstraint(
            -_INF, _INF, self.yaw_vars).evaluator()

        self.nv_axis = n + nf
        self.prog = MathematicalProgram()
        self.vars = self.prog.NewContinuousVariables(2 * self.nv_axis, "v")
        nv = 2 * self.nv_axis
        self.cost = self.prog.AddQuadraticCost(
            np.eye(nv), np.zeros(nv), self.vars, is_convex=True).evaluator()
        rows = len(self.check_k) * 8 + 2 * nf
        self.constraint = self.prog.AddLinearConstraint(
            np.zeros((rows, nv)), -np.full(rows, _INF), np.full(rows, _INF),
            self.vars).evaluator()
        self.pin = self.prog.AddBoundingBoxConstraint(-_INF, _INF, self.vars).evaluator()

        self.fallback = ClarabelSolver()
        self.solver = OsqpSolver()
        self.options = SolverOptions()
        for name, value in (("eps_abs", 1e-4), ("eps_rel", 1e-4), ("polishing", 1),
                            ("max_iter", 4000), ("verbose", 0)):
            self.options.SetOption(OsqpSolver.id(), name, value)

    # -- one iteration ----------------------------------------------------------------

    def first_free_step(self, t0: float) -> int:
        """The first footstep still free at t0: it lands more than one period later."""
        i = max(self.gait.step_index(t0), 0)
        while self.gait.touchdown(i) <= t0 + self.config.period_s + 1e-9:
            i += 1
        return i

    def solve(self, t0: float, com_state: np.ndarray, steps: dict[int, Footstep],
              reference: ReferencePath,
              warm_start: tuple[int, np.ndarray] | None = None,
              zmp_shift: np.ndarray | None = None) -> NmpcResult:
        """Plan from time t0 and CoM state (3, 2) = (c, c_dot, c_ddot) x (x, y), given
        the footsteps known so far (at least every step before the first free one).
        `zmp_shift` (2, m): a known load's move of the ZMP over the horizon
        (`walking.load`): the LIPM's ZMP plus it is kept in the support polygon and
        tracked to the feet (None: no load).
        `warm_start`: the previous successful iteration's `NmpcResult.warm_start` (None:
        start from the nominal footsteps and zero jerks). Nothing of the call is kept
        (the programs are a workspace that every solve re-sets in full): the result
        depends only on the arguments and on the gait's `n_steps` at the call."""
        start, start_cpu = time.perf_counter(), time.process_time()
        c, nf = self.config, self.nf
        i0 = self.first_free_step(t0)
        exists = np.array([self.gait.exists(i0 + j) for j in range(nf)])
        # The reference where the plan reads it, in one query: at the free footsteps'
        # touchdowns (their headings), at their mid-stance (their places) and at the samples.
        touchdowns = np.array([self.gait.touchdown(i0 + j) for j in range(nf)])
        mid_stance_s = (c.step_duration_s + c.double_support_s) / 2
        sample_t = t0 + self.sample_offsets
        poses = reference.poses(np.concatenate([touchdowns, touchdowns + mid_stance_s,
                                                sample_t]))
        yaws, ok = self._solve_yaws(i0, exists, steps, poses[:nf, 2])
        if not ok:
            return NmpcResult(False, np.zeros((self.n, 2)), i0, [], time.perf_counter() - start,
                              time.process_time() - start_cpu)
        load_shift = np.zeros(2) if zmp_shift is None else np.asarray(zmp_shift, dtype=float)
        tracked = (poses[2 * nf:, :2], reference.velocities(sample_t)[:, :2])
        solution, ok = self._solve_positions(t0, i0, exists, yaws, com_state, steps, tracked,
                                             poses[nf:2 * nf, :2], warm_start, load_shift)
        footsteps = []
        if ok:
            fx = solution[self.n:self.nv_axis]
            fy = solution[self.nv_axis + self.n:]
            for j in np.flatnonzero(exists):
                footsteps.append(Footstep(self.gait.side(i0 + j), float(fx[j]), float(fy[j]),
                                          float(yaws[j]), self.gait.touchdown(i0 + j)))
            footsteps = self._flag_reach_limits(i0, footsteps, steps)
        jerk = np.stack([solution[:self.n], solution[self.nv_axis:self.nv_axis + self.n]], 1)
        return NmpcResult(ok, jerk, i0, footsteps, time.perf_counter() - start,
                          time.process_time() - start_cpu, solution if ok else None)

    def _solve_yaws(self, i0, exists, steps, target):
        """The free footsteps' yaws toward the reference's headings `target` (nf,) at
        their touchdowns."""
        c, nf = self.config, self.nf
        last = i0 - 1 if self.gait.exists(i0 - 1) else self.gait.n_steps - 1
        previous_yaw = steps[last].yaw
        # The reference's headings on the feet's 2 pi branch: a path whose theta is pi + a
        # off by 2 pi (a wrapped measurement) asks for the same turn, not a full turn back.
        target = target + 2 * math.pi * round((previous_yaw - target[0]) / (2 * math.pi))
        anchor = np.zeros(nf)
        anchor[0] = previous_yaw
        q = self.yaw_hessian
        b = -2 * (c.w_yaw * target + c.w_yaw_smooth * self.yaw_diff.T @ anchor)
        limit = np.where(exists, c.max_step_yaw_rad, _INF)
        fixed = self._fixed_slots(i0, lambda step: step.yaw, previous_yaw, exists)
        qp = _Qp(q, b, self.yaw_diff, anchor - limit, anchor + limit,
                 np.where(np.isnan(fixed), -_INF, fixed), np.where(np.isnan(fixed), _INF, fixed))
        return self._solve(qp, (self.yaw_prog, self.yaw_vars, self.yaw_cost, self.yaw_limit,
                                self.yaw_pin), lambda: target)

    def _solve_positions(self, t0, i0, exists, yaws, com_state, steps, tracked, mid_stance,
                         warm_start, load_shift):
        """The CoM jerks and the free footsteps' positions; `tracked`: the reference's
        positions and velocities (n, 2) at the samples, `mid_stance`: its positions (nf, 2)
        at the free footsteps' mid-stance."""
        c, n, nf, nva = self.config, self.n, self.nf, self.nv_axis
        gait = self.gait
        # The footsteps the checks and the reach boxes involve, indices lo .. lo + len - 1:
        # each known (a position, slot -1) or free (its slot), with its yaw. (Past the
        # walk's last step, indices that are no footstep stay zero: nothing reads them.)
        from_step, to_step, blend, _ = gait.phases(t0 + self.check_offsets)
        lo = min(int(from_step.min()), i0 - 1)
        count = max(int(to_step.max()), i0 + nf - 1) - lo + 1
        known_xy, slot, yaw = np.zeros((count, 2)), np.full(count, -1), np.zeros(count)
        for u in range(count):
            if lo + u >= i0:
                slot[u], yaw[u] = lo + u - i0, yaws[lo + u - i0]
            elif lo + u in steps:
                step = steps[lo + u]
                known_xy[u], yaw[u] = (step.x, step.y), step.yaw
        a_zmp, ub_zmp, centre_const, centre_coef = zmp_polygon_rows(
            from_step - lo, to_step - lo, blend, known_xy, slot, yaw, c.sole_length_m / 2,
            c.sole_width_m / 2, c.zmp_inset_m, c.capture_margin_m,
            self.zmp_u, self.zmp_x @ com_state, load_shift, nf)
        slots = np.flatnonzero(exists)
        sign = np.array([1.0 if gait.side(i0 + j) == "left" else -1.0 for j in slots])
        a_reach, lb_reach, ub_reach = self._reach_rows(i0, slots, sign, known_xy, slot, yaw, lo)
        a_rows = np.vstack([a_zmp, a_reach])
        lb_rows = np.concatenate([np.full(len(ub_zmp), -_INF), lb_reach])
        ub_rows = np.concatenate([ub_zmp, ub_reach])

        # Cost, the same Hessian on both axes' (U, F): the tracking terms (constant), the ZMP
        # centring at the samples and the footsteps toward their nominal places.
        ref, ref_v = tracked
        # A footstep's nominal place is the reference at its mid-stance, when the CoM
        # passes over it: the ZMP is on it from its touchdown to the next-but-one liftoff,
        # T + T_ds. At its touchdown it would sit v (T + T_ds) / 2 behind, and the plan
        # walked a restarted reference 20 % slow (0.44 m/s for 0.55).
        lateral = np.column_stack([-np.sin(yaws[slots]), np.cos(yaws[slots])])
        nominal = np.zeros((nf, 2))
        nominal[slots] = mid_stance[slots] + lateral * (sign * c.foot_separation_m / 2)[:, None]
        s = self.sample_checks
        zmp_rows = np.hstack([self.zmp_u[s], -centre_coef[s]])
        q_axis = self.tracking_hessian + 2 * c.w_zmp * zmp_rows.T @ zmp_rows
        q_axis[n:, n:] += np.diag(2 * c.w_footstep * exists)
        b_axes = -(self.velocity_gradient @ (ref_v - self.vel_x @ com_state)
                   + self.position_gradient @ (ref - self.pos_x @ com_state)
                   + 2 * c.w_zmp * zmp_rows.T @ (centre_const[s] - load_shift
                                                 - self.zmp_x[s] @ com_state))
        b_axes[n:] -= 2 * c.w_footstep * nominal * exists[:, None]
        q = 1e-9 * np.eye(2 * nva)
        q[:nva, :nva] += q_axis
        q[nva:, nva:] += q_axis

        free_u = np.full(n, np.nan)
        pin = np.concatenate([free_u, self._fixed_slots(i0, lambda f: f.x, 0.0, exists),
                              free_u, self._fixed_slots(i0, lambda f: f.y, 0.0, exists)])
        free = np.isnan(pin)
        qp = _Qp(q, b_axes.T.reshape(-1), a_rows, lb_rows, ub_rows,
                 np.where(free, -_INF, pin), np.where(free, _INF, pin))
        solution, ok = self._solve(
            qp, (self.prog, self.vars, self.cost, self.constraint, self.pin),
            lambda: self._warm_start(i0, nominal, warm_start))
        return solution, ok and bool(np.all(np.isfinite(solution)))

    def _reach_rows(self, i0, steps, sign, known_xy, slot, yaw, lo):
        """(A, lower, upper): each existing free footstep (its slot in `steps`, `sign` +1
        for a left foot) inside the reachability box of its support sole (the footstep
        before it; the indices as `_solve_positions`')."""
        c = self.config
        box = np.array([-c.reach_backward_m, c.reach_forward_m, c.min_separation_m,
                        c.foot_separation_m + c.reach_outward_m,
                        c.foot_separation_m + c.reach_diagonal_m])
        return reach_rows(steps, i0 + steps - 1 - lo, sign, known_xy, slot, yaw, box,
                          _REACH_INSET_M, self.n, self.nf)

    def _fixed_slots(self, i0, value, unused, exists) -> np.ndarray:
        """Per slot: the pinned value (fixed footsteps; `unused` for steps that do not
        exist), NaN where free."""
        return np.array([value(self.fixed[i0 + j]) if (i0 + j) in self.fixed
                         else (np.nan if exists[j] else unused) for j in range(self.nf)])

    def _solve(self, qp: "_Qp", program: tuple, initial_guess) -> tuple[np.ndarray, bool]:
        """`qp`'s solution and whether it was found: with `config.solver` (daqp on the
        dense data, `_Qp.solve_dense`; or OSQP on `program` = (prog, variables, cost,
        constraint, bounding box), warm-started from `initial_guess()`), then Clarabel on
        `program` if that fails."""
        if self.config.solver == "daqp":
            solution, ok = qp.solve_dense()
            if ok:
                return solution, True
        prog, variables, cost, constraint, box = program
        cost.UpdateCoefficients(qp.Q, qp.b)
        constraint.UpdateCoefficients(qp.A, qp.lower, qp.upper)
        box.set_bounds(qp.x_lower, qp.x_upper)
        if self.config.solver == "osqp":
            prog.SetInitialGuess(variables, initial_guess())
            with _silenced_stdout():
                result = self.solver.Solve(prog, None, self.options)
            if result.is_success():
                return result.GetSolution(variables), True
        result = self.fallback.Solve(prog, None, None)
        return result.GetSolution(variables), result.is_success()

    def _warm_start(self, i0: int, nominal: np.ndarray,
                    warm_start: tuple[int, np.ndarray] | None) -> np.ndarray:
        """The previous solution shifted by one period (jerks) and to the new slots."""
        n, nva = self.n, self.nv_axis
        guess = np.zeros(2 * nva)
        guess[n:nva], guess[nva + n:] = nominal[:, 0], nominal[:, 1]
        if warm_start is None:
            return guess
        previous_i0, previous = warm_start
        shift = i0 - previous_i0
        for axis in range(2):
            u = previous[axis * nva:axis * nva + n]
            f = previous[axis * nva + n:(axis + 1) * nva]
            guess[axis * nva:axis * nva + n - 1] = u[1:]
            kept = f[shift:]
            guess[axis * nva + n:axis * nva + n + len(kept)] = kept
        return guess

    def _flag_reach_limits(self, i0, footsteps, steps):
        """Mark the free footsteps that sit on a face of the reachability box (or a corner
        cut)."""
        c = self.config
        flagged: list[Footstep] = []
        for j, step in enumerate(footsteps):
            support = steps[i0 - 1] if j == 0 else flagged[j - 1]
            at_limit = c.reach_excess(*step_offset(support, step)) > -_REACH_FLAG_TOL
            flagged.append(Footstep(step.side, step.x, step.y, step.yaw, step.touchdown_s,
                                    at_limit))
        return flagged



@dataclasses.dataclass(frozen=True)
class _Qp:
    """min 0.5 x'Qx + b'x subject to lower <= A x <= upper and x_lower <= x <= x_upper."""

    Q: np.ndarray
    b: np.ndarray
    A: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    x_lower: np.ndarray
    x_upper: np.ndarray

    def solve_dense(self) -> tuple[np.ndarray, bool]:
        """daqp (a dense active-set solver), equal bounds held as equalities."""
        lower = np.concatenate([self.x_lower, self.lower])
        upper = np.concatenate([self.x_upper, self.upper])
        sense = np.where(lower == upper, _DAQP_EQUALITY, 0).astype(np.int32)
        x, _, exitflag, _ = daqp.solve(self.Q, self.b, self.A, upper, lower, sense)
        return np.asarray(x), exitflag > 0


@njit(cache=True)
def zmp_polygon_rows(from_u, to_u, blend, known_xy, slot, yaw, half_length, half_width,
                     inset, capture_margin, zmp_u, zmp_free, load_shift, nf):
    """The ZMP-in-polygon rows A [U_x, F_x, U_y, F_y] <= ub at each check, and the
    polygon centres c = const + coef F. At check i the ZMP is zmp_free[i] (the LIPM's
    from the initial state, (m, 2)) + zmp_u[i] U + the load's shift; the centre blends
    the soles `from_u`, `to_u` (indices into the footsteps `known_xy` (known, slot -1) or
    `slot` (free), with their `yaw`) by `blend`; the polygon is the `from` sole's four
    half-planes n . (zmp - c) <= h (h = half length or width, less `inset`; less
    `capture_margin` at the last check, the capture point), and the `to` sole's four
    too where its yaw differs."""
    m, n = zmp_u.shape
    nva = n + nf
    centre_const, centre_coef = np.zeros((m, 2)), np.zeros((m, nf))
    both = np.empty(m, dtype=np.bool_)  # the `to` sole's yaw differs: its rows too
    for i in range(m):
        for p in range(2):
            u = from_u[i] if p == 0 else to_u[i]
            weight = 1.0 - blend[i] if p == 0 else blend[i]
            if slot[u] < 0:
                centre_const[i, 0] += weight * known_xy[u, 0]
                centre_const[i, 1] += weight * known_xy[u, 1]
            else:
                centre_coef[i, slot[u]] += weight
        both[i] = abs(yaw[to_u[i]] - yaw[from_u[i]]) > 1e-9
    rows = 4 * m + 4 * int(both.sum())
    a = np.zeros((rows, 2 * nva))
    ub = np.empty(rows)
    row = 0
    for i in range(m):
        free_x = zmp_free[i, 0] + load_shift[0] - centre_const[i, 0]
        free_y = zmp_free[i, 1] + load_shift[1] - centre_const[i, 1]
        margin = capture_margin if i == m - 1 else inset
        for p in range(2 if both[i] else 1):
            u = from_u[i] if p == 0 else to_u[i]
            c, s = math.cos(yaw[u]), math.sin(yaw[u])
            for nx, ny, h in ((c, s, half_length), (-c, -s, half_length),
                              (-s, c, half_width), (s, -c, half_width)):
                for k in range(n):
                    a[row, k] = nx * zmp_u[i, k]
                    a[row, nva + k] = ny * zmp_u[i, k]
                for j in range(nf):
                    a[row, n + j] = -nx * centre_coef[i, j]
                    a[row, nva + n + j] = -ny * centre_coef[i, j]
                ub[row] = h - margin - nx * free_x - ny * free_y
                row += 1
    return a, ub, centre_const, centre_coef


@njit(cache=True)
def reach_rows(steps, support, sign, known_xy, slot, yaw, box, inset, n, nf):
    """The rows low <= u . (F_j - F_support) <= high of each free footstep j in `steps`,
    for u the support sole's forward axis f = (cos, sin)(yaw) and its outward axis toward
    j's side, o = sign (-sin, cos) (`sign` +1 for a left foot), the box (backward,
    forward, inner, outer) moved `inset` inside; a known support (slot -1) moves the
    bounds. A finite fifth entry of `box`, `diagonal`, adds the rows (o +- f) . (F_j -
    F_support) <= diagonal - inset: the box's outer corners cut."""
    nva = n + nf
    axes = 4 if math.isfinite(box[4]) else 2
    rows = axes * len(steps)
    a, lower, upper = np.zeros((rows, 2 * nva)), np.empty(rows), np.empty(rows)
    for r in range(len(steps)):
        j, u = steps[r], support[r]
        c, s = math.cos(yaw[u]), math.sin(yaw[u])
        ox, oy = -sign[r] * s, sign[r] * c
        for axis in range(axes):
            if axis == 0:
                ux, uy = c, s
            elif axis == 1:
                ux, uy = ox, oy
            else:  # the corner cuts: outward plus forward, outward minus forward
                along = 1.0 if axis == 2 else -1.0
                ux, uy = ox + along * c, oy + along * s
            row = axes * r + axis
            a[row, n + j], a[row, nva + n + j] = ux, uy
            shift = 0.0
            if slot[u] < 0:
                shift = ux * known_xy[u, 0] + uy * known_xy[u, 1]
            else:
                a[row, n + slot[u]] = -ux
                a[row, nva + n + slot[u]] = -uy
            if axis < 2:
                lower[row] = box[2 * axis] + shift + inset
                upper[row] = box[2 * axis + 1] + shift - inset
            else:
                lower[row] = -math.inf
                upper[row] = box[4] + shift - inset
    return a, lower, upper
