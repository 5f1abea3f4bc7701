import numpy as np
import pytest
from pydrake.geometry import Role
from pydrake.multibody.plant import DiscreteContactApproximation
from pydrake.systems.framework import DiagramBuilder

from drake_carry.robot import talos as robot
from drake_carry.robot.meshes import read_binary_stl, write_obj


@pytest.fixture(scope="module")
def world():
    builder = DiagramBuilder()
    plant, scene_graph, talos = robot.add_talos_world(builder)
    plant.Finalize()
    return plant, scene_graph, talos


def test_every_moving_joint_is_actuated_with_urdf_effort_and_rotor_inertia(world):
    plant, _, _ = world
    actuators = [plant.get_joint_actuator(i) for i in plant.GetJointActuatorIndices()]
    names = {a.joint().name() for a in actuators}
    assert len(actuators) == 32
    # Joints whose URDF transmissions Drake does not parse are actuated too.
    for joint in ("torso_1_joint", "torso_2_joint", "head_1_joint", "head_2_joint",
                  "arm_left_6_joint", "arm_left_7_joint", "arm_right_6_joint", "arm_right_7_joint",
                  "gripper_left_joint", "gripper_right_joint"):
        assert joint in names
    knee = plant.GetJointActuatorByName("leg_left_4")
    assert knee.effort_limit() == pytest.approx(300.0)
    assert knee.default_reflected_inertia() == pytest.approx(1e-5 * 100.0**2)
    context = plant.CreateDefaultContext()
    i = knee.joint().velocity_start()
    assert plant.CalcMassMatrix(context)[i, i] > 0.1  # reflected inertia included


def test_plant_is_discrete_sap_at_one_millisecond(world):
    plant, _, _ = world
    assert plant.time_step() == robot.TIME_STEP == 1e-3
    assert plant.get_discrete_contact_approximation() == DiscreteContactApproximation.kSap


def test_half_sitting_puts_soles_on_the_floor_with_corner_spheres_only(world):
    plant, scene_graph, talos = world
    context = plant.CreateDefaultContext()
    config = robot.load_model_config()
    for name in (config.left_sole_frame, config.right_sole_frame):
        assert abs(plant.GetFrameByName(name).CalcPoseInWorld(context).translation()[2]) < 1e-3
    inspector = scene_graph.model_inspector()
    # Four spheres per sole and the floor: no collision meshes.
    assert inspector.NumGeometriesWithRole(Role.kProximity) == 8 + 1
    assert inspector.NumGeometriesWithRole(Role.kIllustration) > 30  # the TALOS visuals


def test_mass_and_half_sitting_com_height():
    assert robot.talos_mass() == pytest.approx(90.27, abs=0.01)
    assert 0.85 < robot.half_sitting_com_height() < 0.90


def test_the_wrist_axis_is_the_pitch_joint_nearest_each_hand():
    model = robot.load_model_config()
    plant = robot.build_control_plant(model)
    context = plant.CreateDefaultContext()
    for side in ("left", "right"):
        hand = plant.GetFrameByName(getattr(model, f"{side}_hand_frame"))
        wrist = plant.GetJointByName(f"arm_{side}_7_joint")
        axis_W = wrist.frame_on_child().CalcPoseInWorld(context).rotation() @ wrist.revolute_axis()
        axis_H = robot.wrist_axis_in_hand(plant, context, hand)
        np.testing.assert_allclose(hand.CalcPoseInWorld(context).rotation() @ axis_H, axis_W,
                                   atol=1e-12)
    with pytest.raises(ValueError, match="no revolute joint"):
        robot.wrist_axis_in_hand(plant, context, plant.world_frame())


def test_stl_to_obj_round_trip(tmp_path):
    triangles = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 0], [0, 1, 0]]],
                         np.float32)
    records = np.zeros(2, dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
    records["v"] = triangles
    stl = tmp_path / "square.stl"
    stl.write_bytes(b"\0" * 80 + np.uint32(2).tobytes() + records.tobytes())
    vertices, faces = read_binary_stl(stl)
    assert vertices.shape == (4, 3) and faces.shape == (2, 3)
    np.testing.assert_allclose(vertices[faces], triangles)
    write_obj(tmp_path / "square.obj", vertices, faces)
    lines = (tmp_path / "square.obj").read_text().splitlines()
    assert sum(line.startswith("v ") for line in lines) == 4
    assert sum(line.startswith("f ") for line in lines) == 2
