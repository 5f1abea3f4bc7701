import numpy as np
import pytest

from drake_carry.partner.admittance import AdmittanceGains, lead_velocity_target

GAINS = AdmittanceGains(damping_n_s_per_m=50.0, dead_band_n=5.0, max_speed_mps=0.4,
                        time_constant_s=0.2, period_s=0.01)


def test_the_target_yields_beyond_the_dead_band_and_saturates():
    assert lead_velocity_target(np.array([3.0, 0.0]), GAINS) == pytest.approx([0, 0])
    assert lead_velocity_target(np.array([0.0, -15.0]), GAINS) == pytest.approx([0, -0.2])
    far = lead_velocity_target(np.array([300.0, 400.0]), GAINS)
    assert far == pytest.approx([0.24, 0.32])  # 0.4 m/s along the force


@pytest.mark.parametrize("field", ["damping_n_s_per_m", "max_speed_mps", "time_constant_s",
                                   "period_s", "dead_band_n"])
def test_bad_gains_are_rejected(field):
    with pytest.raises(ValueError, match=field.split("_n")[0].split("_mps")[0]):
        AdmittanceGains(**{field: -1.0}).validate()
