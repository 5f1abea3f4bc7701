import numpy as np

from drake_carry.geometry import cross3


def test_cross3_is_numpys_cross_to_the_bit():
    rng = np.random.default_rng(0)
    for a, b in rng.standard_normal((100, 2, 3)):
        assert np.array_equal(cross3(a, b), np.cross(a, b))
