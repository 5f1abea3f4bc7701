import dataclasses

import numpy as np
import pytest

from drake_carry.errors import BadInput
from drake_carry.geometry import wrap_angle
from drake_carry.table_model.dynamics import defects
from drake_carry.table_model.generation import (
    GenerationProblem,
    GeneratorSettings,
    TrajectoryGenerator,
    initial_guess,
)
from drake_carry.table_model.weights import PAPER_WEIGHTS, CostWeights, load_weights


@pytest.fixture(scope="module")
def generator() -> TrajectoryGenerator:
    return TrajectoryGenerator()


@pytest.mark.parametrize("goal", [
    (2.5, 0.0, 0.0),            # forward
    (0.0, 3.0, 0.0),            # pure sideways
    (4.0, 0.0, np.pi),          # a 180 degree change of heading
    (-3.0, -3.0, -2.0),         # oblique, backwards, turning
    (6.0, 0.0, 0.0),
])
def test_generation_reaches_the_goal(generator, goal):
    trajectory = generator.generate((0.0, 0.0, 0.0), goal)
    assert trajectory.success, trajectory.message
    final = trajectory.final_pose
    assert np.hypot(*(final[:2] - np.array(goal[:2]))) < 0.05
    assert abs(wrap_angle(final[2] - goal[2])) < 0.05
    # starts at rest at the start, satisfies the dynamics
    np.testing.assert_allclose(trajectory.states[0], 0.0, atol=1e-12)
    h = trajectory.t[1] - trajectory.t[0]
    assert np.max(np.abs(defects(trajectory.states, trajectory.controls, h))) < 1e-9
    assert 2.0 < trajectory.duration_s < 30.0


@pytest.mark.parametrize("coriolis", [0.0, 0.5, 1.0])  # kappa: see test_coriolis.py
def test_the_optimum_is_a_local_minimum(coriolis):
    """Perturbing the optimal controls (and rolling out) never lowers the cost."""
    generator = TrajectoryGenerator(dataclasses.replace(PAPER_WEIGHTS, coriolis=coriolis))
    trajectory = generator.generate((0.0, 0.0, 0.0), (3.0, 1.0, 0.5))
    solver = generator.solver
    h = trajectory.t[1] - trajectory.t[0]
    z = generator.problem.layout.join(trajectory.states, trajectory.controls, h)
    best = solver.cost(z)
    rng = np.random.default_rng(0)
    p = solver.params_from_z(z)
    for _ in range(20):
        delta = 1e-3 * rng.standard_normal(len(p))
        delta[:6] = 0.0
        assert solver.cost(solver.z_from_params(p + delta)) >= best - 1e-12


@pytest.mark.parametrize("coriolis", [0.0, 1.0])
def test_warm_start_converges_at_once(coriolis):
    generator = TrajectoryGenerator(dataclasses.replace(PAPER_WEIGHTS, coriolis=coriolis))
    first = generator.generate((0.0, 0.0, 0.0), (3.0, 1.0, 0.5))
    again = generator.generate((0.0, 0.0, 0.0), (3.0, 1.0, 0.5), warm_start=first)
    assert again.success
    assert again.iterations <= 2
    np.testing.assert_allclose(again.final_pose, first.final_pose, atol=1e-6)


def test_initial_guess_is_dynamically_consistent():
    start = np.array([0.0, 0.0, 0.3, 0.0, 0.0, 0.0])
    states, controls, h = initial_guess(start, np.array([2.0, 1.0, 1.0]), 30)
    assert np.max(np.abs(defects(states, controls, h))) < 1e-12


def test_a_larger_time_weight_makes_it_faster():
    slow = TrajectoryGenerator().generate((0, 0, 0), (3, 0, 0))
    alpha = (10 * PAPER_WEIGHTS.alpha[0], *PAPER_WEIGHTS.alpha[1:])
    fast = TrajectoryGenerator(CostWeights(alpha, PAPER_WEIGHTS.beta)).generate(
        (0, 0, 0), (3, 0, 0))
    assert fast.duration_s < 0.8 * slow.duration_s


EXTENDED = CostWeights((*PAPER_WEIGHTS.alpha[:4], 0.0), PAPER_WEIGHTS.beta,
                       (0.3, 0.2, 0.5, 0.1, 0.4, 0.0, 0.2))  # a4 = 0: exact curvature


def _interval_curvature_matrix(problem: GenerationProblem, z: np.ndarray) -> np.ndarray:
    """The problem's per-interval residual curvature blocks, placed in z's columns."""
    layout = problem.layout
    cols = np.concatenate([layout.state_cols[:-1], layout.control_cols,
                           np.full((layout.n_intervals, 1), layout.step_col)], axis=1)
    matrix = np.zeros((layout.size, layout.size))
    for k, block in enumerate(problem.residual_curvature(z)):
        matrix[np.ix_(cols[k], cols[k])] += block
    return matrix


@pytest.mark.parametrize("trip", ["forward", "return"])
def test_residual_derivatives_match_finite_differences_with_the_extension_on(trip):
    """On the return trip the goal distance is measured in the goal's frame with the
    lateral offset shrunk (lambda 0.3)."""
    weights = dataclasses.replace(EXTENDED, return_lateral=0.3)
    problem = GenerationProblem(GeneratorSettings(n_intervals=6), weights)
    problem.set_trip(trip)
    problem.goal = np.array([2.0, 1.0, 0.5])
    z = np.random.default_rng(0).standard_normal(problem.layout.size)
    z[-1] = 0.15
    eps = 1e-6
    unit = np.eye(len(z))

    def gradient(point):
        r, jacobian = problem.residuals(point)
        return 2.0 * (jacobian.T @ r)

    r, jacobian = problem.residuals(z)
    numeric_jacobian = np.column_stack([(problem.residuals(z + eps * e)[0]
                                         - problem.residuals(z - eps * e)[0]) / (2 * eps)
                                        for e in unit])
    np.testing.assert_allclose(jacobian.toarray(), numeric_jacobian, atol=1e-7)
    numeric_hessian = np.column_stack([(gradient(z + eps * e) - gradient(z - eps * e))
                                       / (2 * eps) for e in unit])
    gauss_newton = 2.0 * (jacobian.T @ jacobian).toarray()
    np.testing.assert_allclose(gauss_newton + _interval_curvature_matrix(problem, z),
                               numeric_hessian, atol=1e-5)


def _covered_at_half_time(trajectory) -> float:
    steps = np.linalg.norm(np.diff(trajectory.poses[:, :2], axis=0), axis=1)
    covered = np.concatenate([[0.0], np.cumsum(steps)])
    return float(np.interp(0.5 * trajectory.duration_s, trajectory.t, covered) / covered[-1])


def test_the_distance_to_goal_term_makes_the_table_start_faster(generator):
    """The paper's rest-to-rest profile is nearly symmetric in time; charging the distance
    to the goal along the way moves the table earlier, as the humans do."""
    eager = TrajectoryGenerator(CostWeights(PAPER_WEIGHTS.alpha, PAPER_WEIGHTS.beta,
                                            (0.02, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)))
    plain = generator.generate((0, 0, 0), (3, 0, 0))
    early = eager.generate((0, 0, 0), (3, 0, 0))
    assert plain.success and early.success
    assert _covered_at_half_time(plain) == pytest.approx(0.5, abs=0.05)
    assert _covered_at_half_time(early) > 0.6
    assert np.linalg.norm(early.final_pose - (3, 0, 0)) < 0.05


@pytest.mark.parametrize("pose", [(0.0, float("nan"), 0.0), (1.0, 2.0), "abc"])
def test_bad_poses_are_rejected(generator, pose):
    with pytest.raises(BadInput):
        generator.generate(pose, (1.0, 0.0, 0.0))


def test_weights_files(tmp_path):
    path = tmp_path / "w.json"
    PAPER_WEIGHTS.save(path)
    assert load_weights(str(path)) == PAPER_WEIGHTS
    path.write_text('{"alpha": [1, 2, 3], "beta": [1, 2, 3, 4]}')
    with pytest.raises(BadInput, match="5 alpha"):
        load_weights(str(path))
    EXTENDED.save(path)
    assert load_weights(str(path)) == EXTENDED
    assert "gamma" not in PAPER_WEIGHTS.as_dict() and not PAPER_WEIGHTS.extended
    path.write_text('{"alpha": [1, 2, 3, 4, 5], "beta": [1, 2, 3, 4], "gamma": [1, -2, 3, 4]}')
    with pytest.raises(BadInput, match="non-negative"):
        load_weights(str(path))
    path.write_text('{"alpha": [1, 2, 3, 4, 5], "beta": [1, 2, 3, 4], "gamma": [1, 2, 3, 4]}')
    assert load_weights(str(path)).gamma == (1, 2, 3, 4, 0, 0, 0)  # before the jerk and trip
    path.write_text('{"alpha": [1, 2, 3, 4, 5], "beta": [1, 2, 3, 4], "gamma": [1, 2]}')
    with pytest.raises(BadInput, match="7 gamma"):
        load_weights(str(path))
    path.write_text('{"alpha": [1, 2, 3, 4, 5], "beta": [1, 2, 3, 4], "gamma": 3}')
    with pytest.raises(BadInput, match="'gamma' is not a list"):
        load_weights(str(path))
    path.write_text('{"alpha": [1, 2')
    with pytest.raises(BadInput, match="malformed JSON"):
        load_weights(str(path))
    with pytest.raises(BadInput, match="neither"):
        load_weights(str(tmp_path / "missing.json"))


def test_the_jerk_term_makes_the_table_leave_rest_smoothly(generator):
    """Without it the acceleration jumps at the start; with it the first acceleration
    is small and the table still reaches the goal."""
    plain = generator.generate((0, 0, 0), (3, 1, 0.5))
    jerk = CostWeights(PAPER_WEIGHTS.alpha, PAPER_WEIGHTS.beta,
                       (0.0, 0.0, 0.0, 0.0, 100.0, 0.0, 0.0))
    smooth = TrajectoryGenerator(jerk).generate((0, 0, 0), (3, 1, 0.5))
    assert plain.success and smooth.success
    first, sizes = np.linalg.norm(smooth.controls[0]), np.linalg.norm(smooth.controls, axis=1)
    assert first < 0.4 * np.linalg.norm(plain.controls[0]) and first < 0.5 * sizes.max()
    jumps = np.linalg.norm(plain.controls, axis=1)
    assert jumps[0] > 0.9 * jumps.max()  # the plain one starts near its largest acceleration
    assert np.hypot(*(smooth.final_pose[:2] - (3, 1))) < 0.05


def test_a_return_trip_is_quicker_when_its_time_costs_more(generator):
    priced = CostWeights(PAPER_WEIGHTS.alpha, PAPER_WEIGHTS.beta,
                         (0.0, 0.0, 0.0, 0.0, 0.0, 2 * PAPER_WEIGHTS.alpha[0], 0.0))
    both = TrajectoryGenerator(priced)
    forward = both.generate((0, 0, 0), (3, 1, 0.5))
    back = both.generate((0, 0, 0), (3, 1, 0.5), trip="return")
    plain = generator.generate((0, 0, 0), (3, 1, 0.5), trip="return")  # g5 = 0: no difference
    assert forward.success and back.success and plain.success
    assert back.duration_s < 0.85 * forward.duration_s
    assert plain.duration_s == pytest.approx(forward.duration_s, rel=1e-6)
    again = both.generate((0, 0, 0), (3, 1, 0.5))  # the trip is set per call
    assert again.duration_s == pytest.approx(forward.duration_s, rel=1e-6)
    with pytest.raises(BadInput, match="trip must be one of"):
        both.generate((0, 0, 0), (3, 1, 0.5), trip="there")


def test_the_linear_goal_distance_lets_a_longer_carriage_take_longer():
    """Charged squared (g0), the distance to the goal pulls harder the farther the goal:
    8 m take hardly longer than 2 m. Charged linearly (g6), the pull is the same at any
    distance, so the duration grows with the distance, as a walking pace would have it."""
    def durations(gamma):
        generator = TrajectoryGenerator(CostWeights(PAPER_WEIGHTS.alpha, PAPER_WEIGHTS.beta,
                                                    gamma))
        runs = [generator.generate((0, 0, 0), (d, 0, 0)) for d in (2.0, 8.0)]
        assert all(run.success for run in runs)
        assert all(abs(run.final_pose[0] - d) < 0.05 for run, d in zip(runs, (2.0, 8.0)))
        return [run.duration_s for run in runs]

    short, long = durations((0.02, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
    assert long < 1.15 * short
    short, long = durations((0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.05))
    assert long > 1.35 * short
