import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from drake_carry.partner.admittance import AdmittanceGains
from drake_carry.systems.force_admittance import ForceAdmittance

GAINS = AdmittanceGains(damping_n_s_per_m=50.0, dead_band_n=5.0, max_speed_mps=0.4,
                        time_constant_s=0.2, period_s=0.01, turn_radius_m=0.5,
                        max_turn_rate_rad_s=0.3)
HANDS = [-0.6, 0.3, 0.9, -0.6, -0.3, 0.9]  # 0.6 m behind the table's centre at the origin


def _wrench(left_force, right_force, torque_z=0.0):
    return np.concatenate([[0, 0, torque_z], left_force, [0, 0, torque_z], right_force])


def _admittance(pivot=(0.0, 0.0)):
    system = ForceAdmittance(2, GAINS, pivot)
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    system.GetInputPort("hand_positions").FixValue(context, HANDS)
    system.GetInputPort("table_pose").FixValue(context, [0.0, 0.0, 0.0])
    return system, simulator, context


def test_the_lead_velocity_follows_the_summed_horizontal_hand_force_with_a_lag():
    system, simulator, context = _admittance()
    # 10 N forward on each hand (20 N in all: 0.3 m/s), and a vertical load that is ignored
    system.GetInputPort("hand_wrench").FixValue(context, _wrench([10, 0, -50], [10, 0, -50]))
    lead = system.GetOutputPort("lead_velocity")
    simulator.AdvanceTo(GAINS.time_constant_s)
    early = lead.Eval(context)
    assert 0.15 < early[0] < 0.25 and early[1:] == pytest.approx([0.0, 0.0])  # 1 - 1/e
    simulator.AdvanceTo(10 * GAINS.time_constant_s)
    assert lead.Eval(context) == pytest.approx([0.3, 0.0, 0.0], abs=1e-3)
    # the smoothed pull itself, for the controller's feed-forward
    assert system.GetOutputPort("smoothed_force").Eval(context) == pytest.approx([20.0, 0.0],
                                                                                  abs=1e-2)
    system.GetInputPort("hand_wrench").FixValue(context, _wrench([0, 10, 0], [0, -10, 0]))
    simulator.AdvanceTo(20 * GAINS.time_constant_s)  # the hands squeezed together: no lead
    assert lead.Eval(context) == pytest.approx([0.0, 0.0, 0.0], abs=1e-3)


def test_a_partner_turning_the_table_makes_the_lead_turn_it_too():
    # the table at (1, 2) turned a half turn, TALOS's hands 0.6 m behind its centre
    # (world +x) and the partner's grip (the pivot) 0.6 m ahead of it (world -x)
    system, simulator, context = _admittance(pivot=(0.6, 0.0))
    system.GetInputPort("table_pose").FixValue(context, [1.0, 2.0, np.pi])
    system.GetInputPort("hand_positions").FixValue(context, [1.6, 1.7, 0.9, 1.6, 2.3, 0.9])
    # the partner's couple: 8 N m about its grip, its pull 20 N to -y through it
    # (TALOS's hands feel the couple and the pull's moment about them, 20 N x 1.2 m)
    system.GetInputPort("hand_wrench").FixValue(
        context, _wrench([0, -10, 0], [0, -10, 0], (8.0 + 20 * 1.2) / 2))
    simulator.AdvanceTo(10 * GAINS.time_constant_s)
    lead = system.GetOutputPort("lead_velocity").Eval(context)
    # 8 N m is 16 N at 0.5 m: 0.22 m/s there, 0.44 rad/s capped at 0.3; the grip moves at
    # (20 - 5) / 50 = 0.3 m/s to -y; the centre, 0.6 m on its +x side, turns 0.18 m/s to +y
    assert lead == pytest.approx([0.0, -0.3 + 0.6 * 0.3, 0.3], abs=1e-3)
