"""TALOS and a simulated human carry the table to a goal of your choice, from Python:
the scenario from diagrams/carry.yaml, simulated with Drake's Simulator, with its replay.

    python examples/carry_from_python.py [OUT_DIR]    (EXAMPLE_DURATION_S=2 for a short run)
"""

import os
import sys
import time
from pathlib import Path

from pydrake.systems.analysis import Simulator

from drake_carry.api import (
    CarryScenario,
    Dataset,
    build_carry_diagram,
    carry_report,
    load_scenario,
    path_view,
    result_of,
    start_recording,
    write_replay,
)

scenario = load_scenario(CarryScenario, "carry")  # the shipped defaults
scenario.goal = [-3.0, 0.0, 3.1416]               # the table's goal (x, y, theta), world frame
scenario.partner.max_force_n = 50.0               # the human's horizontal pull, at most (N)
sim, human_path, _ = build_carry_diagram(scenario, Dataset(), html=True)

simulator = Simulator(sim.diagram)
start_recording(sim)
began = time.perf_counter()
simulator.AdvanceTo(float(os.environ.get("EXAMPLE_DURATION_S", sim.duration_s)))
result = result_of(sim, simulator.get_context(), wall_s=time.perf_counter() - began)

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out")
write_replay(sim, result, out / "carry_from_python.html", path_view("table_pose"))
for key, value in carry_report(scenario, sim, result, human_path).items():
    print(f"{key}: {value}")
