import numpy as np
import pytest

from drake_carry.cli import main
from drake_carry.scenarios import runner, walk_metrics
from drake_carry.scenarios.walk import WalkScenario, build_walk_diagram


@pytest.mark.slow
@pytest.mark.parametrize("generator", ["nmpc", "fixed"])
def test_walks_half_a_metre_tracking_the_plan(generator):
    scenario = WalkScenario(path="straight", speed_mps=0.3, distance_m=0.5, generator=generator)
    sim = build_walk_diagram(scenario, foot_forces=True)
    result = runner.run(sim, sim.duration_s)
    assert not result.fell and result.qp_failures == 0
    assert result.duration_s < sim.duration_s or generator == "fixed"  # the NMPC walk ends itself
    kin = walk_metrics.kinematics(result.state)
    steps = walk_metrics.landings(result.signals)
    feet = [s.foot for s in steps]
    assert len(steps) >= 3 and all(a != b for a, b in zip(feet, feet[1:-1]))  # alternating
    assert walk_metrics.com_rmse(kin.com, result.signals) < 0.01
    assert walk_metrics.landing_errors(kin.soles, steps, 100).max() < 0.01
    assert walk_metrics.travelled_distance(kin.soles, steps, 100) == pytest.approx(0.5, abs=0.02)
    # standing again at the end
    assert np.all(result.foot_fz.sum(axis=0)[-100:] > 0.9 * 90.27 * 9.81)


@pytest.mark.parametrize("flags, key", [(["--speed", "0"], "speed_mps"),
                                        (["--distance", "-1"], "distance_m")])
def test_walk_rejects_bad_speed_or_distance(flags, key, capsys):
    assert main(["walk", *flags, "--json"]) == 2
    assert key in capsys.readouterr().err
