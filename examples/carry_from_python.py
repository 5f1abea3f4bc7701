"""TALOS and a simulated human lift the table, carry it to a goal of your choice, set it
down and let go, from Python: the scenario from diagrams/carry.yaml, simulated with
Drake's Simulator (until the task is over), with its replay.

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
    draw_overlays,
    load_scenario,
    path_view,
    result_of,
    start_recording,
    write_replay,
)

scenario = load_scenario(CarryScenario, "carry")  # the shipped defaults
scenario.goal = [-2.0, 0.0, 0.0]    # the table's centre 2 m behind TALOS's start, no turn
scenario.partner.max_force_n = 25.0  # each of the human's hands pulls at most 25 N
sim, human_path, place = build_carry_diagram(scenario, Dataset(), html=True)

simulator = Simulator(sim.diagram)  # it stops itself once the table is handled
start_recording(sim)
began = time.perf_counter()
simulator.AdvanceTo(float(os.environ.get("EXAMPLE_DURATION_S", sim.duration_s)))
result = result_of(sim, simulator.get_context(), wall_s=time.perf_counter() - began)

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out")
draw_overlays(sim, result)  # the human, the forces, the prediction, the footsteps
write_replay(sim, result, out / "carry_from_python.html", path_view("table_pose"))
for key, value in carry_report(scenario, sim, result, human_path, place).items():
    print(f"{key}: {value}")
