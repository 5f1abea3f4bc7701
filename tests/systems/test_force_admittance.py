import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from drake_carry.partner.admittance import AdmittanceGains
from drake_carry.systems.force_admittance import ForceAdmittance

GAINS = AdmittanceGains(damping_n_s_per_m=50.0, dead_band_n=5.0, max_speed_mps=0.4,
                        time_constant_s=0.2, period_s=0.01)


def _wrench(left_force, right_force):
    return np.concatenate([[0, 0, 0], left_force, [0, 0, 0], right_force])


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
