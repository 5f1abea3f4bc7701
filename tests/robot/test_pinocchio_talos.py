"""Pinocchio's TALOS over a plant's coordinates: the same map wherever TALOS sits in the
plant, and a clear refusal of a TALOS it cannot map."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, MultibodyPlant
from pydrake.systems.framework import DiagramBuilder

from drake_carry.robot.pinocchio_talos import PinocchioTalos
from drake_carry.robot.table import add_table
from drake_carry.robot.talos import add_talos, build_control_plant


def test_talos_beside_the_table_maps_as_talos_alone():
    """TALOS's own state (its model instance's) in a plant with the table maps to the
    same Pinocchio state, with the same rotors, as in a TALOS-only plant."""
    alone = build_control_plant()
    plant, _ = AddMultibodyPlantSceneGraph(DiagramBuilder(), 1e-3)
    add_table(plant)
    talos = add_talos(plant)
    plant.Finalize()
    rng = np.random.default_rng(3)
    context = alone.CreateDefaultContext()
    q, v = alone.GetPositions(context), rng.normal(size=alone.num_velocities())
    q[7:] += 0.1 * rng.normal(size=len(q) - 7)
    maps = [PinocchioTalos(alone), PinocchioTalos(plant, talos)]
    for talos_map in maps:
        talos_map.set_state(q, v)
    for name in ("q_p", "v_p", "a_b", "R"):
        np.testing.assert_array_equal(getattr(maps[0], name), getattr(maps[1], name))
    assert maps[0].model.armature.max() > 0
    np.testing.assert_array_equal(maps[0].model.armature, maps[1].model.armature)


def test_a_talos_without_its_floating_base_is_refused():
    plant = MultibodyPlant(1e-3)
    talos = add_talos(plant)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base_link", talos),
                     RigidTransform([0, 0, 1.0]))
    plant.Finalize()
    with pytest.raises(ValueError, match="one floating base"):
        PinocchioTalos(plant, talos)


def test_an_unknown_frame_is_named():
    with pytest.raises(KeyError, match="no frame named 'hand_of_god'"):
        PinocchioTalos(build_control_plant()).frame_id("hand_of_god")
