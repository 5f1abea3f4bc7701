import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable, RevoluteJoint, SpatialInertia

from drake_carry.control.model import RobotModel
from drake_carry.robot import talos

FRAMES = ("left_sole_link", "right_sole_link", "gripper_left_base_link",
          "gripper_right_base_link", "base_link", "torso_2_link")


@pytest.fixture(scope="module")
def model():
    return RobotModel(talos.build_control_plant())


def random_state(model, seed):
    """A state with the floating base turned, moved and moving, and a quaternion of norm
    1.01 (the plant normalises it)."""
    rng = np.random.default_rng(seed)
    q = model.plant.GetPositions(model.plant.CreateDefaultContext())
    quaternion = rng.standard_normal(4)
    q[:4] = 1.01 * quaternion / np.linalg.norm(quaternion)
    q[4:7] = rng.standard_normal(3)
    q[model.joint_q] += 0.3 * rng.standard_normal(len(model.joint_q))
    return q, rng.standard_normal(model.nv)


def plant_context(plant, q, v):
    context = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(context, np.concatenate([q, v]))
    return context


def assert_close(mine, plants, relative=1e-10):
    np.testing.assert_allclose(mine, plants, rtol=0, atol=relative * max(np.abs(plants).max(), 1))


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_terms_equal_the_plants_in_its_coordinates(model, seed):
    plant, world, wrt = model.plant, model.plant.world_frame(), JacobianWrtVariable.kV
    q, v = random_state(model, seed)
    model.update(q, v)
    context = plant_context(plant, q, v)
    assert_close(model.M, plant.CalcMassMatrix(context))
    p, velocity = model.com()
    assert_close(p, plant.CalcCenterOfMassPositionInWorld(context))
    assert_close(velocity, plant.CalcCenterOfMassTranslationalVelocityInWorld(context))
    for name in FRAMES:
        frame = plant.GetFrameByName(name)
        R, p, J, bias = model.frame_kinematics(frame)
        X = frame.CalcPoseInWorld(context)
        assert_close(R, X.rotation().matrix())
        assert_close(p, X.translation())
        assert_close(J, plant.CalcJacobianSpatialVelocity(context, wrt, frame, np.zeros(3),
                                                          world, world))
        assert_close(bias, plant.CalcBiasSpatialAcceleration(
            context, wrt, frame, np.zeros(3), world, world).get_coeffs())


def test_frame_quantities_are_those_of_the_latest_state(model):
    plant, frame = model.plant, model.plant.GetFrameByName("left_sole_link")
    fresh = RobotModel(plant)
    for seed in (4, 5):  # two states: the second must not see the first's
        q, v = random_state(model, seed)
        model.update(q, v)
        kinematics = model.frame_kinematics(frame)
        fresh.update(q, v)
        for mine, theirs in zip(kinematics, fresh.frame_kinematics(frame)):
            assert np.array_equal(mine, theirs)
        X = model.frame_pose(frame)
        assert np.array_equal(kinematics.R, X.rotation().matrix())
        assert np.array_equal(kinematics.p, X.translation())


def test_h_gathers_coriolis_gravity_and_joint_damping(model):
    plant = model.plant
    damping = np.zeros(model.nv)
    for i in plant.GetJointIndices():
        joint = plant.get_joint(i)
        start, size = joint.velocity_start(), joint.num_velocities()
        damping[start : start + size] = joint.default_damping_vector()
    assert damping.max() > 0  # TALOS's URDF damps its joints
    q, v = random_state(model, 6)
    model.update(q, v)
    context = plant_context(plant, q, v)
    expected = (plant.CalcBiasTerm(context) - plant.CalcGravityGeneralizedForces(context)
                + damping * v)
    assert_close(model.h, expected)


def test_the_rotors_reflected_inertia_is_in_the_mass_matrix(model):
    plant = model.plant
    actuator = plant.get_joint_actuator(plant.GetJointActuatorIndices()[0])
    reflected = actuator.default_rotor_inertia() * actuator.default_gear_ratio() ** 2
    assert reflected > 0.01  # TALOS's SRDF rotors
    i = actuator.joint().velocity_start()
    q, v = random_state(model, 7)
    model.update(q, v)
    bare = plant_context(plant, q, v)
    actuator.SetRotorInertia(bare, 0.0)
    assert model.M[i, i] - plant.CalcMassMatrix(bare)[i, i] == pytest.approx(reflected)


def test_a_plant_that_is_not_the_urdfs_is_refused():
    plant = MultibodyPlant(talos.TIME_STEP)
    talos_instance = talos.add_talos(plant)
    weight = plant.AddRigidBody("weight", talos_instance,
                                SpatialInertia.SolidSphereWithMass(2.0, 0.05))
    plant.WeldFrames(plant.GetFrameByName("torso_2_link"), weight.body_frame(),
                     RigidTransform([0.2, 0.0, 0.0]))
    plant.Finalize()
    with pytest.raises(ValueError, match="Pinocchio model and the plant disagree on the mass"):
        RobotModel(plant)


def test_a_joint_unknown_to_the_urdf_is_named():
    plant = MultibodyPlant(talos.TIME_STEP)
    talos_instance = talos.add_talos(plant)
    weight = plant.AddRigidBody("weight", talos_instance,
                                SpatialInertia.SolidSphereWithMass(2.0, 0.05))
    plant.AddJoint(RevoluteJoint("extra_joint", plant.GetFrameByName("torso_2_link"),
                                 weight.body_frame(), [0.0, 0.0, 1.0]))
    plant.Finalize()
    with pytest.raises(ValueError, match="joint 'extra_joint' is not in TALOS's URDF"):
        RobotModel(plant)


def test_a_frame_unknown_to_the_urdf_is_named(model):
    with pytest.raises(KeyError, match="no frame named 'world'"):
        model.frame_kinematics(model.plant.world_frame())


def test_actuator_rows_select_what_the_actuation_matrix_does(model):
    B = model.plant.MakeActuationMatrix()
    y = np.random.default_rng(0).standard_normal(model.nv)
    assert np.array_equal(B.T @ y, y[model.actuator_rows])
    assert set(model.unactuated) == set(range(6))  # the floating base
