import numpy as np
import pytest
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import SpatialInertia

from drake_carry.geometry import (
    free_body_motion,
    mean_heading,
    point_motion,
    rotation_error,
)
from tests.conftest import motion_of


def test_rotation_error_is_drakes_angle_axis_everywhere():
    rng = np.random.default_rng(1)
    angles = [0.0, 1e-9, 1e-4, 0.3, 1.5, 3.0, 3.1, 3.14159]
    for angle in angles:
        for _ in range(20):
            R_WA = RotationMatrix(RollPitchYaw(rng.uniform(-3, 3, 3)))
            axis = rng.standard_normal(3)
            turn = RotationMatrix(AngleAxis(angle, axis / np.linalg.norm(axis)))
            R_WC = turn @ R_WA  # C is A turned by `angle` about `axis`, in world
            expected = angle * axis / np.linalg.norm(axis)
            np.testing.assert_allclose(rotation_error(R_WA.matrix(), R_WC.matrix()), expected,
                                       atol=1e-9)


def test_free_body_motion_is_the_plants_body_pose_and_velocity():
    plant = MultibodyPlant(0.0)
    body = plant.AddRigidBody("box", SpatialInertia.SolidBoxWithMass(1.0, 1.0, 0.5, 0.2))
    plant.Finalize()
    context = plant.CreateDefaultContext()
    rng = np.random.default_rng(2)
    for scale in (1.0, 1.0 + 3e-7, 1.0 - 1e-5):  # a simulated quaternion drifts off unit norm
        state = rng.standard_normal(13)
        state[:4] *= scale / np.linalg.norm(state[:4])
        plant.SetPositionsAndVelocities(context, state)
        X_WB = plant.EvalBodyPoseInWorld(context, body)
        V_WB = plant.EvalBodySpatialVelocityInWorld(context, body)
        R, p, w, v = free_body_motion(state)
        np.testing.assert_allclose(R, X_WB.rotation().matrix(), rtol=0, atol=2e-15)  # ulps
        assert np.array_equal(p, X_WB.translation())
        assert np.array_equal(np.concatenate([w, v]), V_WB.get_coeffs())


def test_point_motion_is_drakes_shifted_spatial_velocity():
    rng = np.random.default_rng(3)
    for _ in range(10):
        X_WB = RigidTransform(RotationMatrix(RollPitchYaw(rng.uniform(-3, 3, 3))),
                              rng.standard_normal(3))
        V_WB = SpatialVelocity(rng.standard_normal(3), rng.standard_normal(3))
        p_BQ = rng.standard_normal(3)
        p_WQ, v_WQ = point_motion(*motion_of(X_WB, V_WB), p_BQ)
        np.testing.assert_allclose(p_WQ, X_WB.multiply(p_BQ), atol=1e-12)
        np.testing.assert_allclose(
            v_WQ, V_WB.Shift(X_WB.rotation().multiply(p_BQ)).translational(), atol=1e-12)


def test_mean_heading_is_halfway_across_pi():
    assert mean_heading(0.2, 0.6) == pytest.approx(0.4)
    assert abs(np.cos(mean_heading(3.1, -3.1))) == pytest.approx(1.0)
