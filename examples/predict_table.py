"""`TablePredictor` alone, in a small Diagram fed by table poses of your own: a table
sliding along x while it turns, sampled by a `TrajectorySource`; the predictor fits the
last N0 poses and prints where it says the table is going.

    python examples/predict_table.py
"""

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from drake_carry.api import PredictionSettings, PredictorStatus, TablePredictor


def table_pose(t: np.ndarray) -> np.ndarray:
    """Your table (x, y, theta): 0.5 m/s along x, drifting left, turning at 0.2 rad/s."""
    return np.vstack([0.5 * t, 0.02 * t**2, 0.2 * t])


t = np.linspace(0.0, 3.0, 31)
poses = table_pose(t)

builder = DiagramBuilder()
source = builder.AddSystem(TrajectorySource(PiecewisePolynomial.FirstOrderHold(t, poses)))
settings = PredictionSettings(n0=50, n_oc=150, step=0.02)  # fit 1 s, predict 2 s ahead
predictor = builder.AddSystem(TablePredictor(settings))
builder.Connect(source.get_output_port(), predictor.GetInputPort("table_pose"))
diagram = builder.Build()

simulator = Simulator(diagram)
simulator.AdvanceTo(2.0)
context = predictor.GetMyContextFromRoot(simulator.get_context())
path = predictor.GetOutputPort("predicted_path").Eval(context)
status = predictor.GetOutputPort("status").Eval(context)
print(f"prediction at t = 2.0 s ({PredictorStatus(int(status[0])).name}, "
      f"{status[1]:.0f} failures), beside the true pose:")
for time_s, pose in zip(path.t[::20], path.poses[::20]):
    truth = table_pose(np.array([time_s]))[:, 0]
    print(f"  t = {time_s:4.2f} s  x, y, theta = {pose[0]:6.3f} m {pose[1]:6.3f} m "
          f"{pose[2]:6.3f} rad   (true {truth[0]:6.3f} {truth[1]:6.3f} {truth[2]:6.3f})")
