"""Whole-body controller timing: QP tick (daqp vs Drake's OSQP on the same QP) \
and walk real-time factor.

Run: `.venv/bin/python benchmarks/bench_controller.py [--walk-seconds S]`.
"""

import argparse
import time

import daqp
import numpy as np
from pydrake.solvers import MathematicalProgram, OsqpSolver

from drake_carry.control.config import load_controller_config
from drake_carry.control.controller import References, WholeBodyController
from drake_carry.robot import talos
from drake_carry.scenarios import runner
from drake_carry.scenarios.walk import WalkScenario, build_walk_diagram

TICKS = 400


def _median_ms(fn, n: int = TICKS) -> tuple[float, float]:
    times = []
    for _ in range(n):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return float(np.median(times) * 1e3), float(np.percentile(times, 95) * 1e3)


def _captured_qp(core: WholeBodyController, ref: References):
    """The daqp arguments of one tick."""
    captured = {}
    original = daqp.solve

    def spy(*args):
        captured["args"] = [np.array(a) for a in args]
        return original(*args)

    daqp.solve = spy
    try:
        core.step(core.default_posture, np.zeros(core.model.nv), ref)
    finally:
        daqp.solve = original
    return captured["args"]


def _osqp_tick(H, c, A, upper, lower):
    """Same QP through MathematicalProgram + OsqpSolver, coefficients updated in place."""
    n = H.shape[0]
    prog = MathematicalProgram()
    x = prog.NewContinuousVariables(n)
    cost = prog.AddQuadraticCost(H, c, x)
    bounds = prog.AddBoundingBoxConstraint(lower[:n], upper[:n], x)
    rows = prog.AddLinearConstraint(A, lower[n:], upper[n:], x)
    solver = OsqpSolver()

    def tick():
        cost.evaluator().UpdateCoefficients(H, c)
        bounds.evaluator().set_bounds(lower[:n], upper[:n])
        rows.evaluator().UpdateCoefficients(A, lower[n:], upper[n:])
        result = solver.Solve(prog)
        assert result.is_success()

    return tick


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--walk-seconds", type=float, default=4.0,
                        help="simulated seconds of walk to time")
    args = parser.parse_args(argv)
    if not args.walk_seconds > 0.01:
        parser.error(f"--walk-seconds must be more than 0.01 s (ten ticks), got "
                     f"{args.walk_seconds}")
    model = talos.load_model_config()
    core = WholeBodyController(talos.build_control_plant(model), model, load_controller_config())
    rows = []
    for label, contact in (("double support", (True, True)), ("single support", (True, False))):
        ref = core.standing_references(contact, swing_lift_m=0.03)
        q, v = core.default_posture, np.zeros(core.model.nv)
        tick_ms, tick_p95 = _median_ms(lambda q=q, v=v, ref=ref: core.step(q, v, ref))
        H, c, A, upper, lower, sense = _captured_qp(core, ref)
        daqp_ms, _ = _median_ms(lambda qp=(H, c, A, upper, lower, sense): daqp.solve(*qp))
        osqp_ms, _ = _median_ms(_osqp_tick(H, c, A, upper, lower), n=100)
        rows.append((label, tick_ms, tick_p95, daqp_ms, osqp_ms, H.shape[0], A.shape[0]))
    print(f"{'case':<16} {'tick_median_ms':>15} {'tick_p95_ms':>12} {'daqp_solve_ms':>14} "
          f"{'osqp_mp_solve_ms':>17} {'variables':>10} {'rows':>5}")
    for label, tick, p95, dq, osqp, n, m in rows:
        print(f"{label:<16} {tick:>15.3f} {p95:>12.3f} {dq:>14.3f} {osqp:>17.3f} {n:>10d} {m:>5d}")

    scenario = WalkScenario(path="straight", speed_mps=0.2, distance_m=10.0)
    sim = build_walk_diagram(scenario)
    result = runner.run(sim, args.walk_seconds)
    print()
    print(f"{'closed loop':<16} {'sim_s':>6} {'wall_s':>7} {'realtime_factor':>16} "
          f"{'wbc_ms_median':>14} {'wbc_ms_p95':>11}")
    p95 = float(np.percentile(result.status[2, 1:], 95) * 1e3)
    print(f"{'walk 0.2 m/s':<16} {result.duration_s:>6.1f} {result.wall_s:>7.2f} "
          f"{result.realtime_factor:>16.2f} {result.wbc_ms_median:>14.3f} {p95:>11.3f}")


if __name__ == "__main__":
    main()
