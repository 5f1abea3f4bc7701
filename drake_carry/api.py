"""The public Python API: what a script imports to build, run and replay each scenario,
and the LeafSystems to wire into a Diagram of one's own. Everything here stays importable
from `drake_carry.api` whatever the modules behind it become (see docs/api.md).

    scenario = load_scenario(CarryScenario, "carry")    # diagrams/carry.yaml
    sim, human_path, place = build_carry_diagram(scenario, Dataset(), html=True)
    result = run(sim, sim.duration_s, "carry.html",     # or a Drake Simulator + result_of
                 overlays=draw_overlays)
    print(carry_report(scenario, sim, result, human_path, place))
"""

from drake_carry.commands.runs import run_spec
from drake_carry.cores import CONTROLLER_PROCESS_VARIABLE
from drake_carry.handling.phases import HandlingSchedule, Phase
from drake_carry.partner.human import PartnerGains
from drake_carry.robot.talos import add_talos_world, build_control_plant, load_model_config
from drake_carry.scenarios.carry import (
    CarryScenario,
    build_carry_diagram,
    carry_report,
    draw_overlays,
)
from drake_carry.scenarios.follow import (
    FollowScenario,
    build_follow_diagram,
    follow_report,
    follow_traces,
)
from drake_carry.scenarios.grid import Grid, load_grid
from drake_carry.scenarios.runner import (
    RunResult,
    path_view,
    result_of,
    run,
    start_recording,
    write_replay,
)
from drake_carry.scenarios.settings import load_scenario
from drake_carry.scenarios.stand import StandScenario, build_stand_diagram
from drake_carry.scenarios.walk import WalkScenario, build_walk_diagram, walk_report
from drake_carry.scenarios.wiring import REFERENCE_PORTS, Simulation, robot_walking_config
from drake_carry.study.data import Dataset, MeanTrajectory
from drake_carry.sweep.engine import DaskEngine, PoolEngine, SerialEngine, engine_for
from drake_carry.sweep.rows import RunSpec
from drake_carry.sweep.sweep import SweepResult, run_sweep
from drake_carry.systems.center_of_mass_sensor import CenterOfMassSensor
from drake_carry.systems.force_admittance import ForceAdmittance
from drake_carry.systems.grasp_springs import GraspSprings
from drake_carry.systems.hand_load_model import HandLoadModel
from drake_carry.systems.handling_references import HandlingReferences
from drake_carry.systems.handling_supervisor import HandlingSupervisor
from drake_carry.systems.held_pose_path import HeldPosePath
from drake_carry.systems.human_partner import HumanPartner
from drake_carry.systems.replay_future_path import ReplayFuturePath
from drake_carry.systems.robot_path_adapter import RobotPathAdapter
from drake_carry.systems.snapshot_recorder import SnapshotRecorder
from drake_carry.systems.table_leg_forces import TableLegForces
from drake_carry.systems.table_pose_sensor import TablePoseSensor
from drake_carry.systems.table_predictor import PredictorStatus, TablePredictor
from drake_carry.systems.trajectory_replay import TrajectoryReplay
from drake_carry.systems.walking_pattern_generator import WalkingPatternGenerator
from drake_carry.systems.whole_body_controller import WholeBodyController
from drake_carry.table_model.generation import TrajectoryGenerator
from drake_carry.table_model.prediction import PredictedPath, PredictionSettings
from drake_carry.table_model.weights import CostWeights, load_weights
from drake_carry.walking import ReferencePath, standard_path

__all__ = [
    # data and the table model
    "Dataset", "MeanTrajectory", "CostWeights", "load_weights", "TrajectoryGenerator",
    "PredictionSettings", "PredictedPath",
    # scenarios: settings, Diagrams, metrics
    "load_scenario", "StandScenario", "WalkScenario", "FollowScenario", "CarryScenario",
    "Simulation", "build_stand_diagram", "build_walk_diagram", "build_follow_diagram",
    "build_carry_diagram", "CONTROLLER_PROCESS_VARIABLE", "walk_report", "follow_report",
    "follow_traces", "carry_report",
    "draw_overlays", "PartnerGains", "HandlingSchedule", "Phase",
    # running and replays
    "run", "start_recording", "result_of", "write_replay", "path_view", "RunResult",
    # sweeps
    "engine_for", "SerialEngine", "PoolEngine", "DaskEngine", "RunSpec", "run_sweep",
    "SweepResult", "load_grid", "Grid", "run_spec",
    # TALOS and walking references
    "add_talos_world", "build_control_plant", "load_model_config", "robot_walking_config",
    "REFERENCE_PORTS", "ReferencePath", "standard_path",
    # LeafSystems
    "TablePredictor", "PredictorStatus", "WalkingPatternGenerator", "WholeBodyController",
    "HumanPartner", "ForceAdmittance", "RobotPathAdapter", "TablePoseSensor", "TrajectoryReplay",
    "GraspSprings", "HandlingSupervisor", "HandlingReferences", "TableLegForces", "HandLoadModel",
    "SnapshotRecorder", "HeldPosePath", "ReplayFuturePath", "CenterOfMassSensor",
]
