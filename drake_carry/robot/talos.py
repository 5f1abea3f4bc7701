"""Building the plant: TALOS from example-robot-data, adapted for Drake, and a floor.

TALOS is read at run time from the installed `example-robot-data` package and adapted
in code: STL visuals become cached OBJ files (Meshcat draws those), collision meshes
and `<mimic>` tags are dropped, each sole gets four corner spheres, every moving joint
gets an actuator with the URDF effort limit and the SRDF rotor's reflected inertia,
and the SRDF half-sitting posture is the default configuration.
"""


import dataclasses
import importlib.metadata
import xml.etree.ElementTree as ET
from functools import cache
from pathlib import Path

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.geometry import Box, Sphere
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    CoulombFriction,
    MultibodyPlant,
    MultibodyPlantConfig,
)
from pydrake.multibody.tree import Frame, ModelInstanceIndex, RevoluteJoint
from pydrake.systems.framework import Context, DiagramBuilder

from drake_carry.robot.meshes import cached_obj
from drake_carry.yaml_files import load_typed, resource_text, user_text

MODELS_PACKAGE = "drake_carry.models"  # the repository's models/, installed with the package
TALOS_YAML = "talos.yaml"
TIME_STEP = 1e-3
FLOOR_SIZE_M = 40.0  # square floor, centred on the origin
FLOOR_THICKNESS_M = 1.0


@dataclasses.dataclass
class TalosModelConfig:
    """How TALOS is adapted for Drake (the `model:` section of models/talos.yaml)."""

    urdf: str = "talos_data/robots/talos_reduced.urdf"
    srdf: str = "talos_data/srdf/talos.srdf"
    posture: str = "half_sitting"
    base_body: str = "base_link"
    torso_body: str = "torso_2_link"
    left_sole_frame: str = "left_sole_link"
    right_sole_frame: str = "right_sole_link"
    left_hand_frame: str = "gripper_left_base_link"
    right_hand_frame: str = "gripper_right_base_link"
    sole_length: float = 0.20
    sole_width: float = 0.13
    contact_sphere_radius: float = 0.005
    friction: float = 1.0
    actuated_joint_prefixes: list[str] = dataclasses.field(default_factory=list)

    def sole_corners(self) -> np.ndarray:
        """The four contact corners (4, 3) in a sole frame, on its z = 0 plane."""
        hx, hy = self.sole_length / 2, self.sole_width / 2
        return np.array([[hx, hy, 0.0], [hx, -hy, 0.0], [-hx, -hy, 0.0], [-hx, hy, 0.0]])


def talos_yaml(path: str | Path | None = None) -> tuple[str, str]:
    """The text of a TALOS YAML file (default: the shipped models/talos.yaml) and its name."""
    if path is None:
        return resource_text(MODELS_PACKAGE, TALOS_YAML), f"models/{TALOS_YAML}"
    return user_text(path, "robot model file"), str(path)


def load_model_config(path: str | Path | None = None) -> TalosModelConfig:
    """The `model:` section of a TALOS YAML file (default: the shipped models/talos.yaml)."""
    return load_typed(TalosModelConfig, *talos_yaml(path), child_name="model")


def robots_dir() -> Path:
    """example-robot-data's `robots/` folder in the installed package."""
    dist = importlib.metadata.distribution("example-robot-data")
    folder = Path(dist.locate_file("cmeel.prefix/share/example-robot-data/robots"))
    if not folder.is_dir():
        raise FileNotFoundError(f"example-robot-data has no robots/ folder at {folder}")
    return folder


def _srdf_posture(srdf: Path, name: str) -> tuple[np.ndarray, dict[str, float]]:
    """The root pose [x y z qx qy qz qw] and joint angles of an SRDF group state."""
    for state in ET.parse(srdf).getroot().iter("group_state"):
        if state.get("name") == name:
            values = {j.get("name"): [float(v) for v in j.get("value").split()] for j in state}
            root = np.array(values.pop("root_joint"))
            return root, {k: v[0] for k, v in values.items()}
    raise KeyError(f"{srdf}: no group_state named {name!r}")


def _srdf_rotors(srdf: Path) -> dict[str, tuple[float, float]]:
    """Joint name -> (rotor inertia, gear ratio) from the SRDF's rotor_params."""
    return {
        j.get("name"): (float(j.get("mass")), float(j.get("gear_ratio")))
        for params in ET.parse(srdf).getroot().iter("rotor_params")
        for j in params.iter("joint")
    }


@cache
def _adapted_urdf(urdf: Path) -> tuple[str, tuple[tuple[str, float], ...]]:
    """URDF text for Drake (OBJ visuals, no collisions, no mimic) and joint efforts."""
    tree = ET.parse(urdf)
    root = tree.getroot()
    data_dir = urdf.parent.parent
    for link in root.iter("link"):
        for collision in link.findall("collision"):
            link.remove(collision)
        for mesh in link.iter("mesh"):
            relative = mesh.get("filename").split("talos_data/", 1)[1]
            mesh.set("filename", cached_obj(data_dir / relative).as_uri())
    efforts = []
    for joint in root.iter("joint"):
        for mimic in joint.findall("mimic"):
            joint.remove(mimic)
        for dynamics in joint.iter("dynamics"):
            dynamics.attrib.pop("friction", None)  # Drake has no joint friction
        limit = joint.find("limit")
        if joint.get("type") == "revolute" and limit is not None:
            efforts.append((joint.get("name"), float(limit.get("effort"))))
    for transmission in root.findall("transmission"):
        root.remove(transmission)
    for gazebo in root.findall("gazebo"):
        root.remove(gazebo)
    return ET.tostring(root, encoding="unicode"), tuple(efforts)


def talos_urdf(config: TalosModelConfig | None = None) -> str:
    """The adapted URDF text that `add_talos` parses (OBJ visuals, no collisions, no mimic)."""
    return _adapted_urdf(robots_dir() / (config or load_model_config()).urdf)[0]


def add_talos(plant: MultibodyPlant, config: TalosModelConfig | None = None) -> ModelInstanceIndex:
    """Add the adapted TALOS to an unfinalized plant; returns its model instance."""
    config = config or load_model_config()
    data = robots_dir()
    text, efforts = _adapted_urdf(data / config.urdf)
    (talos,) = Parser(plant, "talos").AddModelsFromString(text, "urdf")
    srdf = data / config.srdf
    rotors = _srdf_rotors(srdf)
    for name, effort in efforts:
        if not name.startswith(tuple(config.actuated_joint_prefixes)):
            continue
        joint = plant.GetJointByName(name, talos)
        actuator = plant.AddJointActuator(name.removesuffix("_joint"), joint, effort)
        rotor_inertia, gear_ratio = rotors.get(name, (0.0, 1.0))
        actuator.set_default_rotor_inertia(rotor_inertia)
        actuator.set_default_gear_ratio(gear_ratio)
    if plant.geometry_source_is_registered():
        _add_sole_spheres(plant, talos, config)
    _set_default_posture(plant, talos, srdf, config)
    return talos


def _add_sole_spheres(plant: MultibodyPlant, talos: ModelInstanceIndex,
                      config: TalosModelConfig) -> None:
    friction = CoulombFriction(config.friction, config.friction)
    r = config.contact_sphere_radius
    for frame_name in (config.left_sole_frame, config.right_sole_frame):
        frame = plant.GetFrameByName(frame_name, talos)
        X_BS = frame.GetFixedPoseInBodyFrame()
        for i, corner in enumerate(config.sole_corners()):
            X_BG = X_BS @ RigidTransform(corner + [0.0, 0.0, r])
            plant.RegisterCollisionGeometry(
                frame.body(), X_BG, Sphere(r), f"{frame_name}_corner_{i}", friction
            )


def _set_default_posture(
    plant: MultibodyPlant, talos: ModelInstanceIndex, srdf: Path, config: TalosModelConfig
) -> None:
    root, angles = _srdf_posture(srdf, config.posture)
    for name, angle in angles.items():
        joint = plant.GetJointByName(name, talos)
        if isinstance(joint, RevoluteJoint):
            joint.set_default_angle(angle)
    x, y, z, qx, qy, qz, qw = root
    pose = RigidTransform(RotationMatrix(Quaternion(qw, qx, qy, qz)), [x, y, z])
    plant.SetDefaultFloatingBaseBodyPose(plant.GetBodyByName(config.base_body, talos), pose)


def add_floor(plant: MultibodyPlant, friction: float = 1.0) -> None:
    """A flat floor: the z = 0 half-space, visual and collision."""
    world = plant.world_body()
    # A thick box rather than a HalfSpace: same contact, and no warning from Drake that
    # half-spaces cannot touch deformable bodies.
    plant.RegisterCollisionGeometry(world, RigidTransform([0, 0, -FLOOR_THICKNESS_M / 2]),
                                    Box(FLOOR_SIZE_M, FLOOR_SIZE_M, FLOOR_THICKNESS_M), "floor",
                                    CoulombFriction(friction, friction))
    plant.RegisterVisualGeometry(world, RigidTransform([0, 0, -0.005]),
                                 Box(FLOOR_SIZE_M, FLOOR_SIZE_M, 0.01), "floor",
                                 [0.8, 0.8, 0.75, 1])


def plant_config(time_step: float = TIME_STEP) -> MultibodyPlantConfig:
    """Discrete plant settings shared by every scenario: SAP at 1 ms."""
    return MultibodyPlantConfig(time_step=time_step, discrete_contact_approximation="sap")


def add_talos_world(builder: DiagramBuilder, config: TalosModelConfig | None = None):
    """Plant + scene graph with TALOS and the floor, NOT finalized (add bodies, then Finalize)."""
    plant, scene_graph = AddMultibodyPlant(plant_config(), builder)
    talos = add_talos(plant, config)
    add_floor(plant, (config or load_model_config()).friction)
    return plant, scene_graph, talos


def build_control_plant(config: TalosModelConfig | None = None) -> MultibodyPlant:
    """A finalized TALOS-only plant for the controller's model (no geometry needed)."""
    plant = MultibodyPlant(TIME_STEP)
    add_talos(plant, config)
    plant.Finalize()
    return plant


@cache
def _half_sitting_summary() -> tuple[float, float]:
    plant = build_control_plant()
    context = plant.CreateDefaultContext()
    return plant.CalcTotalMass(context), float(plant.CalcCenterOfMassPositionInWorld(context)[2])


def talos_mass() -> float:
    """TALOS's total mass, kg."""
    return _half_sitting_summary()[0]


def half_sitting_com_height() -> float:
    """Height of TALOS's centre of mass above the floor in half-sitting, m."""
    return _half_sitting_summary()[1]


def wrist_axis_in_hand(plant: MultibodyPlant, context: Context, hand_frame: Frame) -> np.ndarray:
    """The unit axis, in `hand_frame`, of the revolute joint nearest the frame's body up
    the kinematic tree (past the welds: TALOS's wrist pitch, `arm_*_7_joint`), at the
    plant's `context`."""
    parent_joint = {plant.get_joint(j).child_body().index(): plant.get_joint(j)
                    for j in plant.GetJointIndices()}
    body = hand_frame.body()
    while body.index() in parent_joint:
        joint = parent_joint[body.index()]
        if isinstance(joint, RevoluteJoint):
            R_WJ = joint.frame_on_child().CalcPoseInWorld(context).rotation()
            axis_H = hand_frame.CalcPoseInWorld(context).rotation().inverse() @ (
                R_WJ @ joint.revolute_axis())
            return axis_H / np.linalg.norm(axis_H)
        body = joint.parent_body()
    raise ValueError(f"no revolute joint moves {hand_frame.name()}")
