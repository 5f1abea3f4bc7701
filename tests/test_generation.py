import numpy as np
import pytest

from drake_carry.errors import BadInput
from drake_carry.metrics import wrap_angle
from drake_carry.table_model.generation import TrajectoryGenerator, initial_guess
from drake_carry.table_model.dynamics import defects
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


def test_the_optimum_is_a_local_minimum(generator):
    """Perturbing the optimal controls (and rolling out) never lowers the cost."""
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


def test_warm_start_converges_at_once(generator):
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
    fast = TrajectoryGenerator(CostWeights(alpha, PAPER_WEIGHTS.beta)).generate((0, 0, 0), (3, 0, 0))
    assert fast.duration_s < 0.8 * slow.duration_s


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
    path.write_text('{"alpha": [1, 2')
    with pytest.raises(BadInput, match="malformed JSON"):
        load_weights(str(path))
    with pytest.raises(BadInput, match="neither"):
        load_weights(str(tmp_path / "missing.json"))
