"""Walking pattern generator settings, loaded from YAML with `yaml_load_typed`."""


import dataclasses
import math
from importlib import resources
from pathlib import Path

from drake_carry.errors import BadInput

_CONFIG_FILE = "walk_configs.yaml"


@dataclasses.dataclass
class WalkingConfig:
    """Timing, geometry, limits and weights of the NMPC walking pattern generator.

    `com_height_m` is the LIPM height; the caller should set it from the robot model:
    TALOS's half-sitting CoM height less `com_lowering_m`, the plan lowering the CoM by
    that much over the initial double support (bent knees lengthen the legs' reach).
    `sole_length_m` x `sole_width_m` is the ZMP polygon used by the planner: the real
    TALOS sole (0.22 x 0.134 m) minus a margin.
    The reachability box is expressed in the support-foot frame: forward/backward
    offsets of the new sole centre, and its lateral distance from the support sole
    between `min_separation_m` and `foot_separation_m + reach_outward_m`. A finite
    `reach_diagonal_m` cuts the box's outer corners: the forward or backward offset plus
    the outward step beyond the stance (the lateral distance less `foot_separation_m`)
    at most that, so that a diagonal step is not longer than a straight one.
    The QP checks the ZMP `zmp_checks_per_period` times per period, `zmp_inset_m`
    inside the polygon so that it stays inside between checks too.
    """

    period_s: float = 0.1
    horizon: int = 16
    step_duration_s: float = 0.8
    double_support_s: float = 0.2
    initial_double_support_s: float = 0.8
    standing_s: float = 0.0  # standing still (ZMP between the feet) before that
    com_height_m: float = 0.87
    com_lowering_m: float = 0.0
    swing_height_m: float = 0.05
    sole_length_m: float = 0.20
    sole_width_m: float = 0.12
    foot_separation_m: float = 0.18
    min_separation_m: float = 0.15
    reach_forward_m: float = 0.4
    reach_backward_m: float = 0.4
    reach_outward_m: float = 0.4
    reach_diagonal_m: float = dataclasses.field(default=math.inf, metadata={"inf_allowed": True})
    max_step_yaw_rad: float = 0.35
    zmp_checks_per_period: int = 3
    zmp_inset_m: float = 0.001
    capture_margin_m: float = 0.01
    first_swing: str = "right"
    w_velocity: float = 1.0
    w_position: float = 0.5
    w_zmp: float = 100.0
    w_jerk: float = 1e-4
    w_footstep: float = 10.0
    w_yaw: float = 1.0
    w_yaw_smooth: float = 0.1
    # daqp (dense active set, exact; the default since 2026-12-23) or osqp (warm-started,
    # to 1e-4), Clarabel when it fails; or clarabel
    solver: str = "daqp"

    def validate(self) -> "WalkingConfig":
        """Raise `BadInput` for settings the generator cannot run with."""
        positive = ("period_s", "step_duration_s", "double_support_s", "initial_double_support_s",
                    "com_height_m",
                    "sole_length_m", "sole_width_m", "foot_separation_m")
        for name in positive:
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise BadInput(f"walking config: {name} must be positive, got {value}")
        if not (math.isfinite(self.standing_s) and self.standing_s >= 0):
            raise BadInput(f"walking config: standing_s must be >= 0, got {self.standing_s}")
        if not (math.isfinite(self.com_lowering_m)
                and 0 <= self.com_lowering_m < self.com_height_m):
            raise BadInput(f"walking config: com_lowering_m must be in [0, com_height_m), "
                           f"got {self.com_lowering_m}")
        if not self.reach_diagonal_m > 0:  # inf: no corner cut
            raise BadInput(f"walking config: reach_diagonal_m must be > 0, got "
                           f"{self.reach_diagonal_m}")
        if self.horizon < 2:
            raise BadInput(f"walking config: horizon must be >= 2, got {self.horizon}")
        if self.double_support_s >= self.step_duration_s:
            raise BadInput("walking config: double_support_s must be < step_duration_s")
        if self.first_swing not in ("left", "right"):
            raise BadInput(f"walking config: first_swing must be left or right, "
                           f"got {self.first_swing!r}")
        if self.solver not in ("daqp", "osqp", "clarabel"):
            raise BadInput(f"walking config: solver must be daqp, osqp or clarabel, got "
                           f"{self.solver!r}")
        if self.zmp_checks_per_period < 1:
            raise BadInput("walking config: zmp_checks_per_period must be >= 1")
        return self

    def reach_excess(self, forward: float, outward: float) -> float:
        """How far (m) a step's offset in its support sole's frame (`footsteps.step_offset`)
        passes the reach box's forward, backward, outer and corner-cut faces: <= 0
        inside (the inner face, `min_separation_m`, aside)."""
        beyond = outward - self.foot_separation_m  # the outward step beyond the stance
        return max(forward - self.reach_forward_m, -self.reach_backward_m - forward,
                   beyond - self.reach_outward_m, beyond + abs(forward) - self.reach_diagonal_m)

    @property
    def single_support_s(self) -> float:
        return self.step_duration_s - self.double_support_s


def _shipped_file():
    return resources.files("drake_carry") / "resources" / _CONFIG_FILE


def named_configs() -> list[str]:
    """Names of the configurations shipped with the package."""
    import yaml  # a dependency of drake

    return list(yaml.safe_load(_shipped_file().read_text()))


def load_walking_config(name_or_path: str = "paper") -> WalkingConfig:
    """A shipped configuration by name (`paper`, `fast`) or a YAML file of one config."""
    from pydrake.common.yaml import yaml_load_typed

    try:
        if Path(name_or_path).suffix in (".yaml", ".yml"):
            if not Path(name_or_path).is_file():
                raise BadInput(f"walking config file not found: {name_or_path}")
            config = yaml_load_typed(schema=WalkingConfig, filename=name_or_path)
        else:
            if name_or_path not in named_configs():
                raise BadInput(f"unknown walking config {name_or_path!r}; "
                               f"known: {', '.join(named_configs())} or a .yaml file")
            config = yaml_load_typed(schema=WalkingConfig, filename=str(_shipped_file()),
                                     child_name=name_or_path)
    except (RuntimeError, TypeError) as error:
        raise BadInput(f"walking config {name_or_path}: {error}") from error
    return config.validate()
