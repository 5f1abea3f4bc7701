"""The prediction core: problem, collocation Gauss-Newton solver, online predictor."""

import numpy as np
import pytest
import scipy.sparse as sp

from drake_carry.geometry import wrap_angle
from drake_carry.table_model.collocation import (
    BandedKkt,
    CollocationGaussNewton,
    CollocationSettings,
)
from drake_carry.table_model.dynamics import rollout
from drake_carry.table_model.generation import GenerationProblem, GeneratorSettings
from drake_carry.table_model.prediction import PathPredictor, PredictionSettings, shift_solution
from drake_carry.table_model.sqp import NewtonShooting
from drake_carry.table_model.weights import PAPER_WEIGHTS, CostWeights

STEP = 0.015
N0, N_OC = 50, 100


def model_path(n_nodes: int = N_OC + 40, start_heading: float = 3.0) -> np.ndarray:
    """States of the model's own dynamics: varied controls while measured, then least
    effort (zero controls), the motion the prediction problem extrapolates."""
    t = np.arange(N0 - 1) * STEP
    controls = np.zeros((n_nodes - 1, 3))
    controls[:N0 - 1] = np.column_stack([0.4 * np.cos(3 * t), 0.2 * np.sin(2 * t),
                                         0.8 * np.cos(4 * t)])
    return rollout(np.array([0.5, -0.2, start_heading, 0.3, 0.1, 0.4]), controls, STEP)


@pytest.fixture(scope="module")
def predictor() -> PathPredictor:
    return PathPredictor(PredictionSettings(n0=N0, n_oc=N_OC, step=STEP))


def test_recovers_the_future_of_a_model_path(predictor):
    states = model_path()
    update = predictor.update(states[:N0, :3], (N0 - 1) * STEP)
    assert update.success, update.message
    future = states[N0 - 1:N_OC]
    assert update.path.poses.shape == (N_OC - N0 + 1, 3)
    error = np.linalg.norm(update.path.poses[:, :2] - future[:, :2], axis=1)
    assert error.max() < 0.01
    assert np.abs(update.path.poses[:, 2] - future[:, 2]).max() < 0.05
    np.testing.assert_allclose(update.path.t, (N0 - 1 + np.arange(N_OC - N0 + 1)) * STEP)
    assert update.path.d_pred == pytest.approx(np.hypot(*(future[-1, :2] - future[0, :2])),
                                               abs=0.01)


def test_one_warm_step_matches_the_converged_solution(predictor):
    states = model_path()
    previous = predictor.update(states[:N0, :3], (N0 - 1) * STEP).z
    for k in range(N0, N0 + 20):
        update = predictor.update(states[k - N0 + 1:k + 1, :3], k * STEP, previous)
        assert update.success and update.iterations == 1
        previous = update.z
    cold = predictor.update(states[k - N0 + 1:k + 1, :3], k * STEP, max_iterations=20)
    np.testing.assert_allclose(update.path.poses, cold.path.poses, atol=1e-4)


def test_agrees_with_the_newton_shooting_solver(predictor):
    """The same PredictionProblem, solved in shooting form, has the same optimum."""
    states = model_path()
    update = predictor.update(states[:N0, :3], (N0 - 1) * STEP)
    shooting = NewtonShooting(predictor.problem).solve(update.z, max_iterations=5)
    assert shooting.cost == pytest.approx(predictor.solver.cost(update.z), rel=1e-4)
    np.testing.assert_allclose(shooting.z[:6 * N_OC], update.z[:6 * N_OC], atol=1e-4)


def test_a_2pi_jump_in_the_measured_heading_changes_nothing(predictor):
    states = model_path(start_heading=3.0)  # crosses theta = pi
    poses = states[:N0 + 5, :3].copy()
    wrapped = poses.copy()
    wrapped[:, 2] = wrap_angle(wrapped[:, 2])
    assert np.abs(np.diff(wrapped[:, 2])).max() > 6.0  # the jump is in the window
    reference = predictor.update(poses[:N0], (N0 - 1) * STEP)
    jumped = predictor.update(wrapped[:N0], (N0 - 1) * STEP)
    assert jumped.success
    np.testing.assert_allclose(jumped.path.poses[:, :2], reference.path.poses[:, :2], atol=1e-6)
    np.testing.assert_allclose(wrap_angle(jumped.path.poses[:, 2] - reference.path.poses[:, 2]),
                               0.0, atol=1e-6)
    assert abs(jumped.path.poses[0, 2] - wrapped[N0 - 1, 2]) < 0.1  # on the input's branch
    # warm-started updates across the jump
    previous = reference.z
    for k in range(N0, N0 + 5):
        update = predictor.update(wrapped[k - N0 + 1:k + 1], k * STEP, previous)
        assert update.success
        assert abs(wrap_angle(update.path.poses[0, 2] - poses[k, 2])) < 0.05
        previous = update.z


def test_non_finite_poses_fail_cleanly(predictor):
    poses = model_path()[:N0, :3].copy()
    poses[10, 1] = np.nan
    update = predictor.update(poses, 1.0)
    assert not update.success and update.path is None and update.z is None


def test_an_iteration_limit_is_a_failure(predictor):
    """One step from a far-off guess leaves the dynamics violated: not a success."""
    poses = model_path()[:N0, :3]
    update = predictor.update(poses, 1.0, previous=np.zeros(predictor.layout.size),
                              max_iterations=1)
    assert not update.success
    assert update.message == "iteration limit"


def test_shift_solution_drops_the_first_node(predictor):
    layout = predictor.layout
    states = model_path(N_OC)
    controls = np.zeros((N_OC - 1, 3))
    z = layout.join(states, controls, STEP)
    shifted_states, shifted_controls, h = layout.split(shift_solution(layout, z))
    np.testing.assert_allclose(shifted_states[:-1], states[1:])
    np.testing.assert_allclose(shifted_states[-1], rollout(states[-1], controls[:1], STEP)[-1])
    assert h == STEP and not shifted_controls.any()


@pytest.mark.parametrize("n0, n_oc", [(1, 10), (10, 10), (20, 5)])
def test_bad_sizes_are_rejected(n0, n_oc):
    with pytest.raises(ValueError):
        PredictionSettings(n0=n0, n_oc=n_oc)


def test_the_collocation_form_rejects_a_free_step_problem():
    with pytest.raises(ValueError, match="fixed step"):
        CollocationGaussNewton(GenerationProblem(GeneratorSettings(), PAPER_WEIGHTS))


@pytest.mark.parametrize("coriolis", [0.0, 0.7])
def test_the_riccati_and_banded_kkt_steps_are_the_qp_solvers_step(coriolis):
    """The default step (a Riccati recursion), the KKT system solved by banded LU and
    Clarabel's interior-point solve of the same QP give the same updates, cold and warm."""
    states = model_path()
    weights = CostWeights(PAPER_WEIGHTS.alpha, PAPER_WEIGHTS.beta, coriolis=coriolis)
    paths = {}
    for solver in ("riccati", "banded", "clarabel"):
        settings = PredictionSettings(n0=N0, n_oc=N_OC, step=STEP,
                                      solver=CollocationSettings(qp_solver=solver))
        predictor = PathPredictor(settings, weights)
        update = predictor.update(states[:N0, :3], (N0 - 1) * STEP)
        warm = predictor.update(states[1:N0 + 1, :3], N0 * STEP, update.z)
        assert update.success and warm.success, (solver, update.message, warm.message)
        paths[solver] = np.concatenate([update.path.poses, warm.path.poses])
    assert PredictionSettings().solver.qp_solver == "riccati"
    np.testing.assert_allclose(paths["riccati"], paths["banded"], atol=1e-9)
    np.testing.assert_allclose(paths["banded"], paths["clarabel"], atol=1e-7)


def test_a_step_that_is_not_positive_definite_is_a_failed_step_not_a_nan():
    from drake_carry.table_model.riccati import riccati_step

    N, n, m = 4, 6, 3
    F, G = np.tile(np.eye(n), (N, 1, 1)), np.zeros((N, n, m))
    X, U, ok = riccati_step(np.ones((N + 1, n)), np.zeros((N + 1, n)), np.zeros((N, m)),
                            np.zeros((N, m)), F, G, np.zeros((N, n)))  # no control cost
    assert not ok and np.isfinite(X).all() and np.isfinite(U).all()


def test_a_singular_kkt_system_is_a_failed_step_not_a_nan():
    predictor = PathPredictor(PredictionSettings(n0=N0, n_oc=N_OC, step=STEP,
                                                 solver=CollocationSettings(qp_solver="banded")))
    kkt = predictor.solver._kkt
    assert isinstance(kkt, BandedKkt) and kkt.bandwidth < 16  # one interval's coupling
    n_x = predictor.layout.size - 1
    assert kkt.solve(np.zeros(len(kkt._a_at[0])), np.ones(n_x), np.ones(6 * (N_OC - 1))) is None


def test_an_unknown_step_solver_is_refused():
    with pytest.raises(ValueError, match="qp_solver must be one of riccati, banded"):
        CollocationSettings(qp_solver="gurobi")


def test_the_extension_velocity_terms_slow_the_predicted_future():
    """With speed costs on (gamma g1..g3) the least-effort future decelerates; the fit of
    the measurements stays as close, and the shooting form agrees on the optimum."""
    states = model_path()
    slowing = PathPredictor(PredictionSettings(n0=N0, n_oc=N_OC, step=STEP),
                            CostWeights(PAPER_WEIGHTS.alpha, PAPER_WEIGHTS.beta,
                                        (0.0, 0.3, 0.3, 0.3, 0.0, 0.0, 0.0)))
    plain = PathPredictor(PredictionSettings(n0=N0, n_oc=N_OC, step=STEP))
    slow = slowing.update(states[:N0, :3], (N0 - 1) * STEP)
    fast = plain.update(states[:N0, :3], (N0 - 1) * STEP)
    assert slow.success and fast.success
    assert slow.path.d_pred < 0.95 * fast.path.d_pred
    fitted = slowing.layout.split(slow.z)[0][:N0, :2]
    assert np.abs(fitted - states[:N0, :2]).max() < 0.01
    shooting = NewtonShooting(slowing.problem).solve(slow.z, max_iterations=5)
    assert shooting.cost == pytest.approx(slowing.solver.cost(slow.z), rel=1e-4)



def test_the_compiled_sparse_product_is_scipys():
    from drake_carry.table_model.collocation import csr_arrays, sparse_product

    rng = np.random.default_rng(3)
    matrix = sp.random(40, 30, density=0.1, random_state=4, format="csc")
    x, y = rng.standard_normal(30), rng.standard_normal(40)
    np.testing.assert_allclose(sparse_product(*csr_arrays(matrix), x), matrix @ x, atol=1e-14)
    np.testing.assert_allclose(sparse_product(*csr_arrays(matrix.T), y), matrix.T @ y,
                               atol=1e-14)
