"""The NMPC's compiled constraint rows against the sole geometry they encode."""

import numpy as np
import pytest

from drake_carry.walking.footsteps import Footstep, polygon_margin, step_offset, support_polygon
from drake_carry.walking.nmpc import reach_rows, zmp_polygon_rows

LENGTH, WIDTH, INSET = 0.2, 0.1, 0.001


def polygon_rows(zmp_free, sole_yaws, blend=0.0, known=((1.0, 2.0), (1.1, 2.2))):
    """One check (no jerk variable: n = 0), between two known soles; the one check is
    the last, which keeps the capture margin (here INSET too)."""
    return zmp_polygon_rows(np.array([0]), np.array([1]), np.array([blend]),
                            np.array(known), np.array([-1, -1]), np.array(sole_yaws),
                            LENGTH / 2, WIDTH / 2, INSET, INSET, np.zeros((1, 0)),
                            np.array([zmp_free]), np.zeros(2), 0)


@pytest.mark.parametrize("point, inside", [((1.0, 2.0), True), ((1.0, 2.09), True),
                                           ((1.06, 2.0), False), ((1.0, 2.11), False)])
def test_a_single_sole_polygon_holds_the_points_of_the_rotated_sole(point, inside):
    """A sole at (1, 2) turned a quarter turn: 0.2 m along y, 0.1 m along x."""
    a, ub, const, coef = polygon_rows(point, [np.pi / 2, np.pi / 2])
    assert a.shape == (4, 0) and coef.shape == (1, 0)  # one sole's four half-planes
    assert np.all(ub >= 0) == inside
    sole = support_polygon([Footstep("left", 1.0, 2.0, np.pi / 2, 0.0)], LENGTH, WIDTH)
    margin = polygon_margin(np.array([point]), sole)[0]
    assert ub.min() == pytest.approx(margin - INSET)


def test_in_double_support_the_centre_blends_and_both_soles_bound_the_zmp():
    a, ub, const, _ = polygon_rows((1.05, 2.1), [0.0, 0.3], blend=0.5)
    np.testing.assert_allclose(const[0], [1.05, 2.1])
    assert len(ub) == 8 and np.all(ub > 0)  # the blended centre is inside both
    assert len(polygon_rows((1.05, 2.1), [0.3, 0.3], blend=0.5)[1]) == 4  # same yaw: 4


def test_a_free_sole_enters_the_rows_through_its_position_variables():
    """Jerk-free (n = 0), one free sole (slot 0) at yaw 0: the rows are n . (z - F) <= h."""
    a, ub, const, coef = zmp_polygon_rows(
        np.array([0]), np.array([0]), np.array([0.0]), np.zeros((1, 2)), np.array([0]),
        np.array([0.0]), LENGTH / 2, WIDTH / 2, INSET, 0.0, np.zeros((1, 0)),
        np.array([[0.3, 0.0]]), np.zeros(2), 1)
    assert coef[0, 0] == 1.0
    footstep_x = np.array([0.25, 0.0])  # (F_x, F_y): 0.05 m behind the ZMP
    assert np.all(a @ footstep_x <= ub)
    assert not np.all(a @ np.array([0.15, 0.0]) <= ub)  # 0.15 m behind: outside


def test_reach_rows_bound_the_step_offset_in_the_support_sole_frame():
    """A left step from a known right support turned a quarter turn: the rows hold
    exactly the offsets `step_offset` measures inside the box."""
    support = Footstep("right", 0.0, 0.0, np.pi / 2, 0.0)
    box = np.array([-0.3, 0.3, 0.15, 0.43, np.inf])
    a, lower, upper = reach_rows(np.array([0]), np.array([0]), np.array([1.0]),
                                 np.array([[support.x, support.y]]), np.array([-1, 0]),
                                 np.array([support.yaw, 0.0]), box, 0.0, 0, 1)
    for x, y in ((-0.2, 0.25), (-0.5, 0.25), (-0.2, 0.4), (-0.1, 0.0)):
        forward, outward = step_offset(support, Footstep("left", x, y, 0.0, 1.0))
        inside = -0.3 <= forward <= 0.3 and 0.15 <= outward <= 0.43
        values = a @ np.array([x, y])
        np.testing.assert_allclose(values, [forward, outward], atol=1e-12)
        assert bool(np.all((lower <= values) & (values <= upper))) == inside


def test_a_finite_diagonal_cuts_the_boxs_outer_corners():
    """The same box with its corners cut at 0.40 m (forward or backward plus outward
    beyond a 0.18 m stance): four rows per step, and a step inside the box but past the
    cut is outside the rows."""
    support = Footstep("right", 0.0, 0.0, 0.0, 0.0)
    box = np.array([-0.3, 0.3, 0.15, 0.43, 0.18 + 0.40])
    a, lower, upper = reach_rows(np.array([0]), np.array([0]), np.array([1.0]),
                                 np.array([[support.x, support.y]]), np.array([-1, 0]),
                                 np.array([support.yaw, 0.0]), box, 0.0, 0, 1)
    assert a.shape == (4, 2)
    for x, y, inside in ((-0.3, 0.42, False), (0.3, 0.42, False), (-0.2, 0.37, True),
                         (-0.3, 0.25, True), (0.1, 0.43, True), (0.25, 0.40, False)):
        values = a @ np.array([x, y])
        assert bool(np.all((lower <= values) & (values <= upper))) == inside, (x, y)
