"""The hands' poses in the walking frame, turned about their midpoint, against Drake's
rigid transforms."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from drake_carry.handling.hands import hand_poses


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_hand_poses_are_drakes_transforms(seed):
    rng = np.random.default_rng(seed)
    hands = [RigidTransform(RollPitchYaw(*rng.normal(scale=1.0, size=3)),
                            [0.4, side * 0.25, 0.9]) for side in (1, -1)]
    x, y, yaw, turn, height = *rng.normal(size=2), *rng.normal(scale=2.0, size=2), 0.8
    middle = np.mean([X.translation()[:2] for X in hands], axis=0)
    poses = hand_poses(x, y, yaw, turn, height, np.array([X.translation()[:2] for X in hands]),
                       np.array([X.rotation().ToQuaternion().wxyz() for X in hands]), middle)
    X_WF = RigidTransform(RotationMatrix.MakeZRotation(yaw), [x, y, 0.0])
    about_middle = (RigidTransform([*middle, 0.0])
                    @ RigidTransform(RotationMatrix.MakeZRotation(turn))
                    @ RigidTransform([*-middle, 0.0]))
    for k, X_FH in enumerate(hands):
        X_WH = X_WF @ about_middle @ X_FH
        pose = poses[7 * k:7 * k + 7]
        np.testing.assert_allclose(pose[:2], X_WH.translation()[:2], atol=1e-12)
        assert pose[2] == height
        quaternion = X_WH.rotation().ToQuaternion().wxyz()
        quaternion *= np.sign(quaternion[0])
        assert pose[3] >= 0
        np.testing.assert_allclose(pose[3:], quaternion, atol=1e-12)
