import numpy as np
import pytest

from drake_carry.geometry import GRAVITY
from drake_carry.systems.hand_load_model import HandLoadModel

MASS = 20.7


def _load(legs, grip, pull=None):
    model = HandLoadModel(MASS)
    context = model.CreateDefaultContext()
    model.GetInputPort("leg_forces").FixValue(context, np.asarray(legs, float))
    model.GetInputPort("grip").FixValue(context, [grip])
    if pull is not None:
        model.GetInputPort("pull").FixValue(context, pull)
    return model.GetOutputPort("hand_wrench").Eval(context).reshape(2, 6)


def test_a_lifted_table_puts_a_quarter_of_its_weight_on_each_hand():
    wrench = _load([0, 0, 0, 0], 1.0)
    assert wrench[:, 5] == pytest.approx([-MASS * GRAVITY / 4] * 2)
    assert np.all(wrench[:, :5] == 0)


def test_the_floor_and_an_open_grip_take_the_load_off():
    standing = MASS * GRAVITY / 4
    assert _load([standing] * 4, 1.0) == pytest.approx(np.zeros((2, 6)))
    assert _load([2 * standing] * 4, 1.0) == pytest.approx(np.zeros((2, 6)))  # pressed down
    half = _load([standing / 2] * 4, 0.5)
    assert half[:, 5] == pytest.approx([-0.5 * MASS * GRAVITY / 8] * 2)
    assert _load([0, 0, 0, 0], 0.0) == pytest.approx(np.zeros((2, 6)))


def test_a_partners_pull_is_shared_by_the_hands_on_top_of_the_weight():
    wrench = _load([0, 0, 0, 0], 1.0, pull=[30.0, -10.0])
    np.testing.assert_allclose(wrench[:, 3:5], [[15.0, -5.0]] * 2)
    assert wrench[:, 5] == pytest.approx([-MASS * GRAVITY / 4] * 2)
    assert np.all(wrench[:, :3] == 0)


def test_with_the_robots_mass_it_gives_the_zmp_shift_of_that_load():
    model = HandLoadModel(MASS, robot_mass=95.0)
    context = model.CreateDefaultContext()
    model.GetInputPort("leg_forces").FixValue(context, np.zeros(4))
    model.GetInputPort("grip").FixValue(context, [1.0])
    model.GetInputPort("hand_positions").FixValue(context, [0.5, 0.2, 0.9, 0.5, -0.2, 0.9])
    com = np.zeros(9)
    com[:3] = [0.1, 0.0, 0.87]
    model.GetInputPort("com_reference").FixValue(context, com)
    load = MASS * GRAVITY / 2  # TALOS's end of a lifted table, 0.4 m ahead of its CoM
    shift = model.GetOutputPort("zmp_shift").Eval(context)
    np.testing.assert_allclose(shift, [load * 0.4 / (95.0 * GRAVITY + load), 0.0], atol=1e-12)
    assert HandLoadModel(MASS).num_output_ports() == 1  # without the mass: the wrench only
