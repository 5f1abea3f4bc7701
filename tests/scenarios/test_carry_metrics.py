import numpy as np
import pytest

from drake_carry.scenarios.carry_metrics import carried_speed, travelled


def test_the_table_speed_counts_the_carry_phase_only():
    t = np.arange(0.0, 3.0, 0.01)
    carrying = (t >= 0.5) & (t < 2.0)
    x = np.clip(t - 0.5, 0.0, None)  # 1 m/s from 0.5 s on, through the settle after 2 s
    speed = carried_speed(np.stack([x, np.zeros_like(x)]), carrying, 0.01)
    assert speed == pytest.approx(1.0, abs=0.01)
    assert carried_speed(np.zeros((2, 5)), np.zeros(5, dtype=bool), 0.01) == 0.0


def test_the_table_travel_is_its_path_length_over_the_carry_without_the_sway():
    t = np.arange(0.0, 4.0, 0.001)
    carrying = (t >= 1.0) & (t < 3.0)
    sway = 0.002 * np.sin(2 * np.pi * 50 * t)  # millimetres back and forth at 50 Hz
    x = np.clip(t - 1.0, 0.0, 1.0) + sway       # 1 m out along x, then 0.5 m back along y
    y = np.clip(t - 2.0, 0.0, None) * 0.5
    travel = travelled(np.stack([x, y]), carrying, 0.001)
    assert travel == pytest.approx(1.5, abs=0.03)
    assert travelled(np.zeros((2, 5)), np.zeros(5, dtype=bool), 0.001) == 0.0
