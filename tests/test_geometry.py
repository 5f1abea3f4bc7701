import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RollPitchYaw, RotationMatrix
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import SpatialInertia

from drake_carry.geometry import cross3, free_body_motion, rotation_error


def test_cross3_is_numpys_cross_to_the_bit():
    rng = np.random.default_rng(0)
    for a, b in rng.standard_normal((100, 2, 3)):
        assert np.array_equal(cross3(a, b), np.cross(a, b))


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
