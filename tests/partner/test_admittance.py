import numpy as np
import pytest

from drake_carry.partner.admittance import (
    AdmittanceGains,
    lead_twist_target,
    lead_velocity_target,
    wrench_about,
)

GAINS = AdmittanceGains(damping_n_s_per_m=50.0, dead_band_n=5.0, max_speed_mps=0.4,
                        time_constant_s=0.2, period_s=0.01, turn_radius_m=0.5,
                        max_turn_rate_rad_s=0.3)


def test_the_target_yields_beyond_the_dead_band_and_saturates():
    assert lead_velocity_target(np.array([3.0, 0.0]), GAINS) == pytest.approx([0, 0])
    assert lead_velocity_target(np.array([0.0, -15.0]), GAINS) == pytest.approx([0, -0.2])
    far = lead_velocity_target(np.array([300.0, 400.0]), GAINS)
    assert far == pytest.approx([0.24, 0.32])  # 0.4 m/s along the force


def test_the_torque_turns_the_table_about_the_pivot_at_the_turn_radius():
    at_centre = np.zeros(2)
    # 7.5 N m is 15 N at 0.5 m: (15 - 5) / 50 = 0.2 m/s there, 0.4 rad/s, capped at 0.3
    assert lead_twist_target(np.zeros(2), 7.5, at_centre, GAINS) == pytest.approx([0, 0, 0.3])
    assert lead_twist_target(np.zeros(2), -5.0, at_centre, GAINS) == pytest.approx([0, 0, -0.2])
    assert lead_twist_target(np.array([0.0, -15.0]), 2.0, at_centre, GAINS) == pytest.approx(
        [0, -0.2, 0])
    # turning left about a pivot 0.6 m ahead (+x) moves the centre to the right
    ahead = np.array([0.6, 0.0])
    assert lead_twist_target(np.zeros(2), -5.0, ahead, GAINS) == pytest.approx(
        [0, 0.6 * -0.2 * -1, -0.2])


def test_a_partner_pushing_its_end_sideways_is_felt_as_a_force_and_a_torque():
    # The partner pushes its end (0.6 m ahead of the centre) 20 N to the left (+y): a
    # static table passes TALOS's hands (0.6 m behind it) 10 N each and 12 N m each
    # about their own points (24 N m in all: 20 N at the 1.2 m between the ends)
    positions = np.array([[-0.6, 0.3, 0.9], [-0.6, -0.3, 0.9]])
    wrenches = np.array([[0, 0, 12.0, 0, 10.0, -50], [0, 0, 12.0, 0, 10.0, -50]])
    force, torque = wrench_about(np.zeros(2), positions, wrenches)
    assert force == pytest.approx([0, 20]) and torque == pytest.approx(0.6 * 20)
    # about the partner's grip the pull alone has no torque: it does not turn the table
    _, at_grip = wrench_about(np.array([0.6, 0.0]), positions, wrenches)
    assert at_grip == pytest.approx(0.0, abs=1e-12)
    # a fore-aft couple of the two hands is a torque about the centre, whatever the point
    couple = np.array([[0, 0, 0, 10.0, 0, 0], [0, 0, 0, -10.0, 0, 0]])
    _, about_centre = wrench_about(np.zeros(2), positions, couple)
    _, about_elsewhere = wrench_about(np.array([3.0, -1.0]), positions, couple)
    assert about_centre == pytest.approx(-6.0) and about_elsewhere == pytest.approx(-6.0)


@pytest.mark.parametrize("field", ["damping_n_s_per_m", "max_speed_mps", "time_constant_s",
                                   "period_s", "dead_band_n", "turn_radius_m",
                                   "max_turn_rate_rad_s"])
def test_bad_gains_are_rejected(field):
    with pytest.raises(ValueError, match=field):
        AdmittanceGains(**{field: -1.0}).validate()
