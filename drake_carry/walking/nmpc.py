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
box. Both programs are built once; each iteration updates their coefficients in place
and warm-starts from the shifted previous solution, which the caller keeps
(`NmpcResult.warm_start`, passed back to the next `solve`; the walking pattern
generator keeps it in its Drake Context): the programs are only a workspace, re-set in
full by every solve. Footsteps landing within the next period are frozen. A terminal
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
from pydrake.solvers import ClarabelSolver, MathematicalProgram, OsqpSolver, SolverOptions

from drake_carry.geometry import GRAVITY
from drake_carry.walking.config import WalkingConfig
from drake_carry.walking.footsteps import Footstep, rotation, sole_halfspaces, step_offset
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
        self._build_programs()

    def _rows(self, ks, taus, quantity):
        rows = [self.preview.rows(int(k), float(tau), quantity) for k, tau in zip(ks, taus)]
        return np.array([r[0] for r in rows]), np.array([r[1] for r in rows])

    # -- programs -------------------------------------------------------------------

    def _build_programs(self) -> None:
        n, nf = self.n, self.nf
        self.yaw_prog = MathematicalProgram()
        self.yaw_vars = self.yaw_prog.NewContinuousVariables(nf, "yaw")
        self.yaw_diff = np.eye(nf) - np.eye(nf, k=-1)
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
        i0 = self.first_free_step(t0)
        exists = np.array([self.gait.exists(i0 + j) for j in range(self.nf)])
        yaws, ok = self._solve_yaws(i0, exists, steps, reference)
        if not ok:
            return NmpcResult(False, np.zeros((self.n, 2)), i0, [], time.perf_counter() - start,
                              time.process_time() - start_cpu)
        load_shift = np.zeros(2) if zmp_shift is None else np.asarray(zmp_shift, dtype=float)
        solution, ok = self._solve_positions(t0, i0, exists, yaws, com_state, steps, reference,
                                             warm_start, load_shift)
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

    def _solve_yaws(self, i0, exists, steps, reference):
        c, nf = self.config, self.nf
        last = i0 - 1 if self.gait.exists(i0 - 1) else self.gait.n_steps - 1
        previous_yaw = steps[last].yaw
        target = reference.poses([self.gait.touchdown(i0 + j) for j in range(nf)])[:, 2]
        # The reference's headings on the feet's 2 pi branch: a path whose theta is pi + a
        # off by 2 pi (a wrapped measurement) asks for the same turn, not a full turn back.
        target = target + 2 * math.pi * round((previous_yaw - target[0]) / (2 * math.pi))
        anchor = np.zeros(nf)
        anchor[0] = previous_yaw
        q = 2 * (c.w_yaw * np.eye(nf) + c.w_yaw_smooth * self.yaw_diff.T @ self.yaw_diff)
        b = -2 * (c.w_yaw * target + c.w_yaw_smooth * self.yaw_diff.T @ anchor)
        limit = np.where(exists, c.max_step_yaw_rad, _INF)
        fixed = self._fixed_slots(i0, lambda step: step.yaw, previous_yaw, exists)
        qp = _Qp(q, b, self.yaw_diff, anchor - limit, anchor + limit,
                 np.where(np.isnan(fixed), -_INF, fixed), np.where(np.isnan(fixed), _INF, fixed))
        return self._solve(qp, (self.yaw_prog, self.yaw_vars, self.yaw_cost, self.yaw_limit,
                                self.yaw_pin), lambda: target)

    def _solve_positions(self, t0, i0, exists, yaws, com_state, steps, reference, warm_start,
                         load_shift):
        c, n, nf, nva = self.config, self.n, self.nf, self.nv_axis
        gait = self.gait

        def source(index):
            """(known position or None, slot or None, yaw) of footstep `index`."""
            if index < i0:
                return steps[index].position, None, steps[index].yaw
            return None, index - i0, float(yaws[index - i0])

        # ZMP polygon at each check: centre = const + coef @ F, normals of both soles
        # (the second sole's rows only where its yaw differs from the first's).
        times = t0 + self.check_k * c.period_s + self.check_tau
        m = len(times)
        from_step, to_step, blend, _ = gait.phases(times)
        parts = np.stack([from_step, to_step], axis=1)  # (m, 2) footstep indices
        weights = np.stack([1 - blend, blend], axis=1)
        indices, where = np.unique(parts, return_inverse=True)
        where = where.reshape(m, 2)
        known_xy, slots, index_yaw = np.zeros((len(indices), 2)), [], []
        for u, index in enumerate(indices):
            known, slot, yaw = source(int(index))
            if known is not None:
                known_xy[u] = known
            slots.append(-1 if slot is None else slot)
            index_yaw.append(yaw)
        slots, index_yaw = np.array(slots), np.array(index_yaw)
        halfspaces = [sole_halfspaces(yaw, c.sole_length_m, c.sole_width_m) for yaw in index_yaw]
        index_normals = np.array([h[0] for h in halfspaces])
        index_offsets = np.array([h[1] for h in halfspaces])
        part_slots = slots[where]
        centre_const = np.einsum("mp,mpk->mk", weights * (part_slots < 0), known_xy[where])
        centre_coef = np.zeros((m, nf))
        for p in range(2):
            free = part_slots[:, p] >= 0
            np.add.at(centre_coef, (np.flatnonzero(free), part_slots[free, p]), weights[free, p])
        normals = index_normals[where].reshape(m, 8, 2)
        offsets = index_offsets[where].reshape(m, 8)
        keep = np.ones((m, 8), dtype=bool)
        keep[:, 4:] = (np.abs(index_yaw[where[:, 1]] - index_yaw[where[:, 0]]) > 1e-9)[:, None]

        offsets[:-1] -= c.zmp_inset_m  # covers the ZMP's excursions between checks
        offsets[-1] -= c.capture_margin_m  # slack for the next iteration's feasibility
        x0x, x0y = com_state[:, 0], com_state[:, 1]
        nx, ny = normals[..., 0, None], normals[..., 1, None]
        zu, cf = self.zmp_u[:, None, :], centre_coef[:, None, :]
        a_zmp = np.concatenate([nx * zu, -nx * cf, ny * zu, -ny * cf], axis=2)[keep]
        free_x = self.zmp_x @ x0x + load_shift[0] - centre_const[:, 0]
        free_y = self.zmp_x @ x0y + load_shift[1] - centre_const[:, 1]
        ub_zmp = (offsets - normals[..., 0] * free_x[:, None]
                  - normals[..., 1] * free_y[:, None])[keep]

        # Reachability box of each free footstep in its support sole's frame.
        a_reach = np.zeros((2 * nf, 2 * nva))
        lb_reach = np.full(2 * nf, -_INF)
        ub_reach = np.full(2 * nf, _INF)
        for j in np.flatnonzero(exists):
            known, slot, yaw = source(i0 + j - 1)
            r = rotation(yaw)
            sign = 1.0 if gait.side(i0 + j) == "left" else -1.0
            axes = (r[:, 0], sign * r[:, 1])
            bounds = ((-c.reach_backward_m, c.reach_forward_m),
                      (c.min_separation_m, c.foot_separation_m + c.reach_outward_m))
            for a, (u, (low, high)) in enumerate(zip(axes, bounds)):
                row = 2 * j + a
                a_reach[row, n + j], a_reach[row, nva + n + j] = u
                shift = 0.0
                if known is not None:
                    shift = u @ known
                else:
                    a_reach[row, n + slot], a_reach[row, nva + n + slot] = -u
                lb_reach[row] = low + shift + _REACH_INSET_M
                ub_reach[row] = high + shift - _REACH_INSET_M
        used = np.repeat(exists, 2)
        a_rows = np.vstack([a_zmp, a_reach[used]])
        lb_rows = np.concatenate([np.full(len(ub_zmp), -_INF), lb_reach[used]])
        ub_rows = np.concatenate([ub_zmp, ub_reach[used]])

        # Cost: the same rows on (U, F) for both axes, different targets.
        sample_t = t0 + (np.arange(n) + 1) * c.period_s
        ref = reference.poses(sample_t)[:, :2]
        ref_v = reference.velocities(sample_t)[:, :2]
        nominal = np.zeros((nf, 2))
        # A footstep's nominal place is the reference at its mid-stance, when the CoM
        # passes over it: the ZMP is on it from its touchdown to the next-but-one liftoff,
        # T + T_ds. At its touchdown it would sit v (T + T_ds) / 2 behind, and the plan
        # walked a restarted reference 20 % slow (0.44 m/s for 0.55).
        mid_stance_s = (c.step_duration_s + c.double_support_s) / 2
        for j in np.flatnonzero(exists):
            step_t = gait.touchdown(i0 + j) + mid_stance_s
            sign = 1.0 if gait.side(i0 + j) == "left" else -1.0
            nominal[j] = reference.pose(step_t)[:2] + rotation(yaws[j])[:, 1] * sign * \
                c.foot_separation_m / 2
        zero_f = np.zeros((n, nf))
        s = self.sample_checks
        blocks = [
            (c.w_velocity, np.hstack([self.vel_u, zero_f]), ref_v, self.vel_x),
            (c.w_position, np.hstack([self.pos_u, zero_f]), ref, self.pos_x),
            (c.w_zmp, np.hstack([self.zmp_u[s], -centre_coef[s]]), centre_const[s] - load_shift,
             self.zmp_x[s]),
            (c.w_jerk, np.hstack([np.eye(n), zero_f]), np.zeros((n, 2)), np.zeros((n, 3))),
            (c.w_footstep, np.hstack([np.zeros((nf, n)), np.diag(exists.astype(float))]),
             nominal, np.zeros((nf, 3))),
        ]
        q_axis = np.zeros((nva, nva))
        b_axes = np.zeros((2, nva))
        for weight, rows, target, state_rows in blocks:
            q_axis += 2 * weight * rows.T @ rows
            for axis, x0 in enumerate((x0x, x0y)):
                b_axes[axis] -= 2 * weight * rows.T @ (target[:, axis] - state_rows @ x0)
        q = 1e-9 * np.eye(2 * nva)
        q[:nva, :nva] += q_axis  # the same on both axes
        q[nva:, nva:] += q_axis

        free_u = np.full(n, np.nan)
        pin = np.concatenate([free_u, self._fixed_slots(i0, lambda f: f.x, 0.0, exists),
                              free_u, self._fixed_slots(i0, lambda f: f.y, 0.0, exists)])
        free = np.isnan(pin)
        qp = _Qp(q, b_axes.reshape(-1), a_rows, lb_rows, ub_rows,
                 np.where(free, -_INF, pin), np.where(free, _INF, pin))
        solution, ok = self._solve(
            qp, (self.prog, self.vars, self.cost, self.constraint, self.pin),
            lambda: self._warm_start(i0, nominal, warm_start))
        return solution, ok and bool(np.all(np.isfinite(solution)))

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
        """Mark the free footsteps that sit on a face of the reachability box."""
        c = self.config
        flagged: list[Footstep] = []
        for j, step in enumerate(footsteps):
            support = steps[i0 - 1] if j == 0 else flagged[j - 1]
            forward, outward = step_offset(support, step)
            limits = (forward - c.reach_forward_m, -c.reach_backward_m - forward,
                      outward - c.foot_separation_m - c.reach_outward_m)
            at_limit = max(limits) > -_REACH_FLAG_TOL
            flagged.append(dataclasses.replace(step, at_reach_limit=bool(at_limit)))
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
