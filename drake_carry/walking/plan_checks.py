"""Checks of a 1 kHz walking plan: ZMP margin, step sizes, crossing, tracking."""

from __future__ import annotations

import numpy as np

from drake_carry.geometry import GRAVITY
from drake_carry.walking.footsteps import Footstep, polygon_margin, step_offset, support_polygon
from drake_carry.walking.plan import WalkPlan
from drake_carry.walking.planner import SIDES


def zmp_margins(plan: WalkPlan) -> np.ndarray:
    """Signed distance (m) of the ZMP, recomputed from the CoM as c - (z_c / g) c_ddot,
    to the edges of the support polygon of the feet in contact at each sample (convex
    hull of the planner's sole rectangles); positive inside."""
    c = plan.config
    zmp = plan.com[:, 0, :2] - plan.com[:, 0, 2:3] / GRAVITY * plan.com[:, 2, :2]
    margins = np.full(len(plan.t), -np.inf)
    polygons: dict[tuple, np.ndarray] = {}
    for i in range(len(plan.t)):
        soles = tuple((side, *np.round(plan.feet[side][i, 0, [0, 1, 3]], 9))
                      for side in SIDES if plan.contact[side][i])
        if not soles:
            continue
        if soles not in polygons:
            steps = [Footstep(s, x, y, yaw, 0.0) for s, x, y, yaw in soles]
            polygons[soles] = support_polygon(steps, c.sole_length_m, c.sole_width_m)
        margins[i] = polygon_margin(zmp[i:i + 1], polygons[soles])[0]
    return margins


def step_table(plan: WalkPlan) -> list[dict]:
    """Each footstep after the initial feet in its support sole's frame:
    forward, outward (lateral sole-centre distance), whether it is inside the box, and
    its size: the larger of the forward/backward and the outward step beyond the
    nominal stance (side by side at foot_separation_m), the box's own measure."""
    c = plan.config
    rows = []
    for support, step in zip(plan.footsteps[1:], plan.footsteps[2:]):
        forward, outward = step_offset(support, step)
        tol = 1e-5  # the QP's tolerance
        inside = (c.reach_excess(forward, outward) <= tol
                  and outward >= c.min_separation_m - tol)
        size = max(abs(forward), outward - c.foot_separation_m)
        rows.append(dict(forward=forward, outward=outward, inside=inside, size=size,
                         yaw_change=step.yaw - support.yaw, at_reach_limit=step.at_reach_limit))
    return rows


def feet_crossed(plan: WalkPlan) -> bool:
    """Whether the left sole centre is ever not to the left of the right one, in the
    frame of the mean foot yaw (the robot frame)."""
    left, right = plan.feet["left"][:, 0], plan.feet["right"][:, 0]
    mean_yaw = (left[:, 3] + right[:, 3]) / 2
    lateral = (-np.sin(mean_yaw) * (left[:, 0] - right[:, 0])
               + np.cos(mean_yaw) * (left[:, 1] - right[:, 1]))
    return bool(np.any(lateral <= 0))


def mean_speed(plan: WalkPlan) -> float:
    """Mean CoM velocity along the reference direction while the reference moves (m/s)."""
    ref = plan.reference
    moving = (plan.t >= ref.start_time) & (plan.t <= ref.end_time)
    ref_v = np.array([ref.velocity(t)[:2] for t in plan.t[moving]])
    speed = np.linalg.norm(ref_v, axis=1)
    direction = ref_v / np.maximum(speed, 1e-9)[:, None]
    along = np.einsum("ij,ij->i", plan.com[moving, 1, :2], direction)
    return float(along[speed > 1e-9].mean())


def summary(plan: WalkPlan) -> dict:
    """The walk-plan report (JSON keys of the `walk-plan` command)."""
    steps = step_table(plan)
    end = plan.reference.pose(plan.reference.end_time)[:2]
    times_ms, cpu_ms = 1e3 * plan.solve_times_s, 1e3 * plan.solve_cpu_times_s
    return dict(
        zmp_margin_min_m=float(zmp_margins(plan).min()),
        max_step_m=max((s["size"] for s in steps), default=0.0),
        steps_outside_box=sum(not s["inside"] for s in steps),
        steps_at_reach_limit=sum(s["at_reach_limit"] for s in steps),
        max_step_yaw_change_rad=max((abs(s["yaw_change"]) for s in steps), default=0.0),
        com_end_error_m=float(np.linalg.norm(plan.com[-1, 0, :2] - end)),
        mean_speed_mps=mean_speed(plan),
        reference_speed_mps=plan.reference.length() / (plan.reference.end_time
                                                       - plan.reference.start_time),
        feet_crossed=feet_crossed(plan),
        qp_failures=plan.qp_failures,
        nmpc_ms_median=float(np.median(times_ms)),
        nmpc_ms_p95=float(np.percentile(times_ms, 95)),
        nmpc_cpu_ms_median=float(np.median(cpu_ms)),
        nmpc_cpu_ms_p95=float(np.percentile(cpu_ms, 95)),
        sole_length_m=plan.config.sole_length_m,
        sole_width_m=plan.config.sole_width_m,
        footsteps=len(plan.footsteps),
        duration_s=float(plan.t[-1]),
    )
