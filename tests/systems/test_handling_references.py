import numpy as np
import pytest
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from drake_carry.systems.handling_references import HandlingReferences

HANDS = [RigidTransform(RollPitchYaw(0.2, -0.4, 0.2), [0.26, 0.38, 0.7]),
         RigidTransform(RollPitchYaw(0.2, 0.4, 2.9), [0.26, -0.38, 0.7])]


def _context(system, com, yaw_left, yaw_right, height=0.9, crouch=0.05, table_yaw=None):
    context = system.CreateDefaultContext()
    heading = (yaw_left + yaw_right) / 2 if table_yaw is None else table_yaw
    system.GetInputPort("table_pose").FixValue(context, [0.0, 0.0, heading])
    system.GetInputPort("com_reference").FixValue(context, com)
    for side, yaw in (("left", yaw_left), ("right", yaw_right)):
        foot = np.zeros(12)
        foot[3] = yaw
        system.GetInputPort(f"{side}_foot_reference").FixValue(context, foot)
    system.GetInputPort("hold_height").FixValue(context, [height])
    system.GetInputPort("crouch").FixValue(context, [crouch])
    return context


def test_the_com_is_lowered_by_the_crouch():
    system = HandlingReferences(HANDS)
    com = np.arange(9, dtype=float)
    out = system.GetOutputPort("com_reference").Eval(_context(system, com, 0, 0, crouch=0.05))
    assert out == pytest.approx(com - [0, 0, 0.05, 0, 0, 0, 0, 0, 0])


def test_the_hands_move_with_the_walking_frame_at_the_asked_height():
    system = HandlingReferences(HANDS)
    com = np.array([1.0, 2.0, 0.8, 0.3, -0.1, 0.0, 0.0, 0.0, 0.0])
    context = _context(system, com, 0.4, 0.6, height=0.9)  # heading 0.5 rad
    poses = system.GetOutputPort("hand_poses").Eval(context).reshape(2, 7)
    X_WF = RigidTransform(RotationMatrix.MakeZRotation(0.5), [1.0, 2.0, 0.0])
    for pose, X_FH in zip(poses, HANDS):
        expected = X_WF @ X_FH
        assert pose[:2] == pytest.approx(expected.translation()[:2])
        assert pose[2] == 0.9
        R = RotationMatrix(Quaternion(pose[3:]))
        assert R.matrix() == pytest.approx(expected.rotation().matrix(), abs=1e-12)
    velocities = system.GetOutputPort("hand_velocities").Eval(context).reshape(2, 6)
    assert velocities == pytest.approx(np.tile([0, 0, 0, 0.3, -0.1, 0], (2, 1)))


def test_the_heading_is_the_feet_mean_across_pi():
    system = HandlingReferences(HANDS)
    _, _, yaw = system.walking_frame(_context(system, np.zeros(9), 3.1, -3.1))
    assert abs(np.cos(yaw)) == pytest.approx(1.0)


def test_the_hands_turn_with_the_table_about_their_midpoint_up_to_a_limit():
    system = HandlingReferences(HANDS, table_yaw_in_robot=np.pi, max_turn_rad=0.5)
    straight = system.GetOutputPort("hand_poses").Eval(
        _context(system, np.zeros(9), 0.0, 0.0, table_yaw=np.pi)).reshape(2, 7)
    np.testing.assert_allclose(straight[:, :2], [X.translation()[:2] for X in HANDS])
    turned = system.GetOutputPort("hand_poses").Eval(
        _context(system, np.zeros(9), 0.0, 0.0, table_yaw=np.pi + 0.2)).reshape(2, 7)
    middle = straight[:, :2].mean(axis=0)
    assert turned[:, :2].mean(axis=0) == pytest.approx(middle)
    arm = straight[0, :2] - middle
    c, s = np.cos(0.2), np.sin(0.2)
    assert turned[0, :2] - middle == pytest.approx([c * arm[0] - s * arm[1],
                                                    s * arm[0] + c * arm[1]])
    far = system.GetOutputPort("hand_poses").Eval(
        _context(system, np.zeros(9), 0.0, 0.0, table_yaw=np.pi - 1.5)).reshape(2, 7)
    c, s = np.cos(-0.5), np.sin(-0.5)  # clipped
    assert far[0, :2] - middle == pytest.approx([c * arm[0] - s * arm[1],
                                                 s * arm[0] + c * arm[1]])


def test_turned_hands_are_turned_about_the_vertical_with_a_nonnegative_w():
    system = HandlingReferences(HANDS, table_yaw_in_robot=0.0, max_turn_rad=0.5)
    com = np.array([1.0, -2.0, 0.8, 0, 0, 0, 0, 0, 0])
    poses = system.GetOutputPort("hand_poses").Eval(
        _context(system, com, 2.9, 3.1, table_yaw=3.0 + 0.3)).reshape(2, 7)  # frame yaw 3.0
    middle = np.mean([X.translation() for X in HANDS], axis=0) * [1, 1, 0]
    turn = (RigidTransform(middle) @ RigidTransform(RotationMatrix.MakeZRotation(0.3))
            @ RigidTransform(-middle))
    X_WF = RigidTransform(RotationMatrix.MakeZRotation(3.0), [1.0, -2.0, 0.0])
    for pose, X_FH in zip(poses, HANDS):
        expected = X_WF @ turn @ X_FH
        assert pose[:2] == pytest.approx(expected.translation()[:2], abs=1e-12)
        assert pose[3] >= 0
        R = RotationMatrix(Quaternion(pose[3:]))
        assert R.matrix() == pytest.approx(expected.rotation().matrix(), abs=1e-12)
