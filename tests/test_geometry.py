import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RollPitchYaw, RotationMatrix

from drake_carry.geometry import cross3, rotation_error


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
