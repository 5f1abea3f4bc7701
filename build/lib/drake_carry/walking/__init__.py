"""NMPC walking pattern generator core (after Naveau et al., RA-L 2017); no Drake systems.

Offline use: `plan_walk(standard_path("straight", 0.2), load_walking_config("paper"))`.
"""

from drake_carry.walking.config import WalkingConfig, load_walking_config
from drake_carry.walking.footsteps import Footstep
from drake_carry.walking.plan import WalkPlan, plan_walk
from drake_carry.walking.planner import WalkingPlanner, WalkSample
from drake_carry.walking.reference_paths import ReferencePath, path_from_csv, standard_path

__all__ = ["Footstep", "ReferencePath", "WalkPlan", "WalkSample", "WalkingConfig",
           "WalkingPlanner", "load_walking_config", "path_from_csv", "plan_walk",
           "standard_path"]
