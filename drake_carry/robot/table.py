"""The study's table as a Drake body that stands on the floor, and where its carriers
hold it.

The table frame T is at the centre of the top surface, x along the table's length,
z up. The table is a top board and four legs, each with visual and collision geometry
(the legs' bottoms touch the floor), its 20.7 kg spread over them.
"""

import dataclasses

import numpy as np
from pydrake.geometry import Box
from pydrake.math import RigidTransform
from pydrake.multibody.plant import CoulombFriction, MultibodyPlant
from pydrake.multibody.tree import BodyIndex, RigidBody, SpatialInertia

from drake_carry.errors import require_nonnegative

# The study's table (data README): 1.22 x 0.8 x 0.77 m, 20.7 kg.
TABLE_LENGTH_M, TABLE_WIDTH_M, TABLE_HEIGHT_M, TABLE_MASS_KG = 1.22, 0.8, 0.77, 20.7
TABLE_TOP_THICKNESS_M, TABLE_LEG_SIDE_M = 0.05, 0.05
TABLE_LEG_MASS_KG = 2.0  # each of four; the top carries the rest (12.7 kg)
TABLE_FRICTION = 0.5  # wooden legs on the floor
LEG_INSET_M = TABLE_LEG_SIDE_M  # from the top's edges to the legs' centres
LEG_X_M = TABLE_LENGTH_M / 2 - LEG_INSET_M
LEG_Y_M = TABLE_WIDTH_M / 2 - LEG_INSET_M
LEG_LENGTH_M = TABLE_HEIGHT_M - TABLE_TOP_THICKNESS_M
# The carriers hold the legs 5 cm under the top board. Each end carries half the table
# (101 N); held higher, TALOS's hands sag under it (its elbows' 18 N m limit) and the
# legs pass within 0.1 m of the floor at each step.
GRASP_BELOW_TOP_M = 0.10
GRASP_HEIGHT_ON_FLOOR_M = TABLE_HEIGHT_M - GRASP_BELOW_TOP_M  # of a grasp spot, table standing
HAND_OUTSIDE_LEG_M = 0.03  # a hand's grasp point is beside the leg's outer face


def leg_centres() -> np.ndarray:
    """(4, 2) xy of the legs in the table frame: (-,-), (-,+), (+,-), (+,+)."""
    return np.array([[sx * LEG_X_M, sy * LEG_Y_M] for sx in (-1, 1) for sy in (-1, 1)])


def leg_feet() -> np.ndarray:
    """(4, 3) the legs' feet (their bottom centres) in the table frame, `leg_centres` order."""
    return np.column_stack([leg_centres(), np.full(4, -TABLE_TOP_THICKNESS_M - LEG_LENGTH_M)])


def grasp_spots(end: int) -> np.ndarray:
    """(2, 3) the two grasp points (table frame) at the table's `end` (+1: the +x legs,
    -1: the -x legs), left then right as seen by a carrier standing at that end facing
    the table: on the legs' outer faces, `GRASP_BELOW_TOP_M` under the top."""
    lateral = LEG_Y_M + HAND_OUTSIDE_LEG_M
    left = -end  # facing -x from the +x end, the carrier's left is the table's -y
    return np.array([[end * LEG_X_M, side * lateral, -GRASP_BELOW_TOP_M]
                     for side in (left, -left)], dtype=float)


def add_table(plant: MultibodyPlant, friction: float = TABLE_FRICTION) -> RigidBody:
    """The table as a free body: a top board and four legs, each a box with visual and
    collision geometry (Coulomb `friction` with what they touch), their masses summed
    into one spatial inertia about the table frame."""
    instance = plant.AddModelInstance("table")
    top = Box(TABLE_LENGTH_M, TABLE_WIDTH_M, TABLE_TOP_THICKNESS_M)
    leg = Box(TABLE_LEG_SIDE_M, TABLE_LEG_SIDE_M, LEG_LENGTH_M)
    top_mass = TABLE_MASS_KG - 4 * TABLE_LEG_MASS_KG
    parts = [("top", top, top_mass, np.array([0.0, 0.0, -TABLE_TOP_THICKNESS_M / 2]))]
    leg_z = -TABLE_TOP_THICKNESS_M - LEG_LENGTH_M / 2
    parts += [(f"leg_{i}", leg, TABLE_LEG_MASS_KG, np.array([x, y, leg_z]))
              for i, (x, y) in enumerate(leg_centres())]
    inertia = SpatialInertia.Zero()
    for _, box, mass, centre in parts:
        inertia += SpatialInertia.SolidBoxWithMass(mass, *box.size()).Shift(-centre)
    table = plant.AddRigidBody("table", instance, inertia)
    wood = [0.6, 0.4, 0.2, 1.0]
    contact = CoulombFriction(friction, friction)
    for name, box, _, centre in parts:
        X_TG = RigidTransform(centre)
        plant.RegisterVisualGeometry(table, X_TG, box, name, wood)
        plant.RegisterCollisionGeometry(table, X_TG, box, name, contact)
    return table


@dataclasses.dataclass
class GraspCompliance:
    """A grasp's spring-damper gains (isotropic), at full grip."""

    force_stiffness_n_per_m: float = 2.0e4
    force_damping_n_s_per_m: float = 300.0
    torque_stiffness_n_m_per_rad: float = 50.0
    torque_damping_n_m_s_per_rad: float = 0.3

    def validate(self) -> "GraspCompliance":
        """Raise ValueError naming the first gain that is not a finite number >= 0;
        returns self."""
        require_nonnegative(self, "grasp")
        return self


@dataclasses.dataclass(frozen=True)
class HandAttachment:
    """A hand frame (on body `hand`, at `X_BH`) held at `X_TH` on the table body."""

    hand: BodyIndex
    X_BH: RigidTransform
    X_TH: RigidTransform



def leg_geometries(plant: MultibodyPlant, table: RigidBody) -> list:
    """The collision GeometryIds of the table's four legs, in `leg_centres` order
    (`add_table` registers the top first, then the legs)."""
    return list(plant.GetCollisionGeometriesForBody(table))[1:5]
