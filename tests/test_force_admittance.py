import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from drake_carry.systems.force_admittance import (AdmittanceGains, ForceAdmittance,
                                                  lead_velocity_target)

GAINS = AdmittanceGains(damping_n_s_per_m=50.0, dead_band_n=5.0, max_speed_mps=0.4,
                        time_constant_s=0.2, period_s=0.01)


def _wrench(left_force, right_force):
    return np.concatenate([[0, 0, 0], left_force, [0, 0, 0], right_force])


def test_the_target_yields_beyond_the_dead_band_and_saturates():
    assert lead_velocity_target(np.array([3.0, 0.0]), GAINS) == pytest.approx([0, 0])
    assert lead_velocity_target(np.array([0.0, -15.0]), GAINS) == pytest.approx([0, -0.2])
    far = lead_velocity_target(np.array([300.0, 400.0]), GAINS)
    assert far == pytest.approx([0.24, 0.32])  # 0.4 m/s along the force


def test_the_lead_velocity_follows_the_summed_horizontal_hand_force_with_a_lag():
    system = ForceAdmittance(2, GAINS)
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    # 10 N forward on each hand (20 N in all: 0.3 m/s), and a vertical load that is ignored
    system.GetInputPort("hand_wrench").FixValue(context, _wrench([10, 0, -50], [10, 0, -50]))
    lead = system.GetOutputPort("lead_velocity")
    simulator.AdvanceTo(GAINS.time_constant_s)
    early = lead.Eval(context)
    assert 0.15 < early[0] < 0.25 and early[1] == pytest.approx(0.0)  # about 1 - 1/e
    simulator.AdvanceTo(10 * GAINS.time_constant_s)
    assert lead.Eval(context) == pytest.approx([0.3, 0.0], abs=1e-3)
    system.GetInputPort("hand_wrench").FixValue(context, _wrench([10, 0, 0], [-10, 0, 0]))
    simulator.AdvanceTo(20 * GAINS.time_constant_s)  # opposed hands squeeze: no lead
    assert lead.Eval(context) == pytest.approx([0.0, 0.0], abs=1e-3)


@pytest.mark.parametrize("field", ["damping_n_s_per_m", "max_speed_mps", "time_constant_s",
                                   "period_s", "dead_band_n"])
def test_bad_gains_are_rejected(field):
    with pytest.raises(ValueError, match=field.split("_n")[0].split("_mps")[0]):
        AdmittanceGains(**{field: -1.0}).validate()
