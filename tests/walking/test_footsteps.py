import numpy as np
import pytest

from drake_carry.walking.footsteps import (
    Footstep,
    polygon_margin,
    step_offset,
    support_polygon,
)


def test_single_sole_margin_is_the_distance_to_the_nearest_edge():
    sole = support_polygon([Footstep("left", 1.0, 2.0, np.pi / 2, 0.0)], 0.2, 0.1)
    points = np.array([[1.0, 2.0], [1.0, 2.09], [1.06, 2.0], [1.0, 2.2]])
    assert polygon_margin(points, sole) == pytest.approx([0.05, 0.01, -0.01, -0.1])


def test_double_support_polygon_is_the_hull_of_both_soles():
    feet = [Footstep("left", 0.0, 0.1, 0.0, 0.0), Footstep("right", 0.0, -0.1, 0.0, 0.0)]
    hull = support_polygon(feet, 0.2, 0.1)
    assert polygon_margin(np.array([[0.0, 0.0]]), hull)[0] == pytest.approx(0.1)


def test_step_offset_uses_the_sole_frame():
    support = Footstep("right", 0.0, 0.0, np.pi / 2, 0.0)
    step = Footstep("left", -0.2, 0.3, np.pi / 2, 1.0)
    assert step_offset(support, step) == pytest.approx((0.3, 0.2))
