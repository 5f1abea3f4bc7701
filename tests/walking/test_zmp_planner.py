"""Cross-check with Drake's closed-form LIPM planner on the same footstep plan."""

import dataclasses

import numpy as np
from pydrake.planning import ZmpPlanner
from pydrake.trajectories import PiecewisePolynomial

from drake_carry.walking import ReferencePath, load_walking_config, plan_walk
from drake_carry.walking.gait import Gait


def test_com_agrees_with_drake_zmp_planner_for_the_same_footsteps():
    config = load_walking_config("fast")
    start = config.initial_double_support_s
    reference = ReferencePath.from_samples([start, start + 4.0], [[0, 0, 0], [1.2, 0, 0]])
    footsteps = plan_walk(reference, config).footsteps
    # Follow those footsteps with the ZMP-centring objective of Drake's planner.
    config = dataclasses.replace(config, w_velocity=0.0, w_position=0.0)
    plan = plan_walk(reference, config, footsteps=footsteps)
    assert np.allclose([s.position for s in plan.footsteps], [s.position for s in footsteps],
                       atol=1e-6)
    gait = Gait(config, len(plan.footsteps) - 2)
    centres = [step.position for step in plan.footsteps]  # footstep i is centres[i + 2]

    def zmp_desired(t):
        phase = gait.phase(t)
        return ((1 - phase.blend) * centres[phase.from_step + 2]
                + phase.blend * centres[phase.to_step + 2])

    times = np.arange(0.0, plan.t[-1] + 1e-9, 0.01)
    zmp_d = PiecewisePolynomial.FirstOrderHold(times, np.array([zmp_desired(t) for t in times]).T)
    planner = ZmpPlanner()
    x0 = np.concatenate([plan.com[0, 0, :2], plan.com[0, 1, :2]])
    # A small acceleration weight: tight ZMP tracking, like our ZMP-centring weight.
    planner.Plan(zmp_d, x0, config.com_height_m, 9.81, np.eye(2), 1e-3 * np.eye(2))
    drake_com = np.array([planner.get_nominal_com().value(t)[:, 0] for t in times])
    ours = plan.com[np.round(times * 1000).astype(int), 0, :2]
    error = np.linalg.norm(drake_com - ours, axis=1)
    assert error.max() < 0.02, error.max()
    assert error.mean() < 0.005, error.mean()
