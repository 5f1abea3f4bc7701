"""The walking pattern generator and the whole-body controller wired by hand around a
MultibodyPlant of TALOS: TALOS walks a straight path at 0.3 m/s, headless.

    python examples/controller_in_your_diagram.py   (EXAMPLE_DURATION_S=2 for a short run)
"""

import os

from pydrake.common.value import AbstractValue
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource

from drake_carry.api import (
    REFERENCE_PORTS,
    WalkingPatternGenerator,
    WholeBodyController,
    add_talos_world,
    build_control_plant,
    load_model_config,
    robot_walking_config,
    standard_path,
)

builder = DiagramBuilder()
plant, scene_graph, talos = add_talos_world(builder)  # TALOS on a floor, 1 ms SAP
plant.Finalize()
model = load_model_config()
controller = builder.AddSystem(WholeBodyController(build_control_plant(model), model))

config = robot_walking_config("fast")  # 0.8 s steps, TALOS's CoM height and stance
generator = builder.AddSystem(WalkingPatternGenerator(config, stop_at_path_end=True))
path = standard_path("straight", 0.3, config.initial_double_support_s, length=0.9)
source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(path)))
builder.Connect(source.get_output_port(), generator.GetInputPort("reference_path"))
for name in REFERENCE_PORTS:  # CoM, feet and contact phase references
    builder.Connect(generator.GetOutputPort(name), controller.GetInputPort(name))
builder.Connect(plant.get_state_output_port(talos), controller.GetInputPort("plant_state"))
builder.Connect(controller.GetOutputPort("actuation"), plant.get_actuation_input_port(talos))
diagram = builder.Build()

simulator = Simulator(diagram)
simulator.AdvanceTo(float(os.environ.get("EXAMPLE_DURATION_S", path.end_time + 2.0)))
root = simulator.get_context()
plant_context = plant.GetMyContextFromRoot(root)
com = plant.CalcCenterOfMassPositionInWorld(plant_context, [talos])
status = controller.GetOutputPort("status").Eval(controller.GetMyContextFromRoot(root))
print(f"t = {root.get_time():.1f} s: CoM at x = {com[0]:.3f} m, height {com[2]:.3f} m; "
      f"{status[1]:.0f} QP failures")
