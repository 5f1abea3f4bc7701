"""The study's table as a Drake body, and the compliant grasps that hold it (one linear
bushing per hand)."""

import dataclasses

import numpy as np
from pydrake.geometry import Box
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import (
    BodyIndex,
    FixedOffsetFrame,
    LinearBushingRollPitchYaw,
    RigidBody,
    SpatialInertia,
)

# The study's table (data README): 1.22 x 0.8 x 0.77 m, 20.7 kg.
TABLE_LENGTH_M, TABLE_WIDTH_M, TABLE_HEIGHT_M, TABLE_MASS_KG = 1.22, 0.8, 0.77, 20.7
TABLE_TOP_THICKNESS_M, TABLE_LEG_SIDE_M = 0.05, 0.05


def add_table(plant: MultibodyPlant) -> RigidBody:
    """The study's table as a free body (frame at the centre of its top surface, x along
    its length), its mass spread as a solid top; visual only (it never touches the floor
    while carried)."""
    instance = plant.AddModelInstance("table")
    p_TCm = np.array([0.0, 0.0, -TABLE_TOP_THICKNESS_M / 2])
    M_TCm = SpatialInertia.SolidBoxWithMass(TABLE_MASS_KG, TABLE_LENGTH_M, TABLE_WIDTH_M,
                                            TABLE_TOP_THICKNESS_M)
    table = plant.AddRigidBody("table", instance, M_TCm.Shift(-p_TCm))
    wood = [0.6, 0.4, 0.2, 1.0]
    plant.RegisterVisualGeometry(table, RigidTransform(p_TCm), Box(
        TABLE_LENGTH_M, TABLE_WIDTH_M, TABLE_TOP_THICKNESS_M), "top", wood)
    leg = Box(TABLE_LEG_SIDE_M, TABLE_LEG_SIDE_M, TABLE_HEIGHT_M - TABLE_TOP_THICKNESS_M)
    inset = TABLE_LEG_SIDE_M
    for sx in (-1, 1):
        for sy in (-1, 1):
            X_TL = RigidTransform([sx * (TABLE_LENGTH_M / 2 - inset),
                                   sy * (TABLE_WIDTH_M / 2 - inset),
                                   -(TABLE_HEIGHT_M + TABLE_TOP_THICKNESS_M) / 2])
            plant.RegisterVisualGeometry(table, X_TL, leg, f"leg_{sx}_{sy}", wood)
    return table


@dataclasses.dataclass
class GraspCompliance:
    """The grasp bushing's gains (isotropic)."""

    force_stiffness_n_per_m: float = 2.0e4
    force_damping_n_s_per_m: float = 300.0
    torque_stiffness_n_m_per_rad: float = 50.0
    torque_damping_n_m_s_per_rad: float = 0.3


@dataclasses.dataclass(frozen=True)
class HandAttachment:
    """A hand frame (on body `hand`, at `X_BH`) held at `X_TH` on the table body."""

    hand: BodyIndex
    X_BH: RigidTransform
    X_TH: RigidTransform


def add_compliant_grasps(plant: MultibodyPlant, table: RigidBody,
                         hands: list[HandAttachment], compliance: GraspCompliance
                         ) -> list[LinearBushingRollPitchYaw]:
    """One linear bushing per hand (frame A) and its hold on the table (frame C)."""
    gains = compliance
    bushings = []
    for index, hand in enumerate(hands):
        body = plant.get_body(hand.hand)
        frame_a = plant.AddFrame(FixedOffsetFrame(f"grasp_{index}_hand", body.body_frame(),
                                                  hand.X_BH))
        frame_c = plant.AddFrame(FixedOffsetFrame(f"grasp_{index}_table", table.body_frame(),
                                                  hand.X_TH))
        bushings.append(plant.AddForceElement(LinearBushingRollPitchYaw(
            frame_a, frame_c, np.full(3, gains.torque_stiffness_n_m_per_rad),
            np.full(3, gains.torque_damping_n_m_s_per_rad),
            np.full(3, gains.force_stiffness_n_per_m), np.full(3, gains.force_damping_n_s_per_m))))
    return bushings
