import numpy as np
import pytest

from drake_carry.scenarios import walk_metrics


def _references(contact: np.ndarray) -> dict[str, np.ndarray]:
    n = contact.shape[1]
    left, right = np.zeros((12, n)), np.zeros((12, n))
    left[0], right[0] = np.linspace(0, 1, n), np.linspace(0, 1, n)
    return {"contact_phase": contact, "left_foot_reference": left,
            "right_foot_reference": right, "com_reference": np.zeros((9, n))}


def test_landings_and_stepping_time_from_the_contact_phase():
    contact = np.ones((2, 10))
    contact[1, 2:4] = 0  # right swing, lands at sample 4
    contact[0, 6:8] = 0  # left swing, lands at sample 8
    references = _references(contact)
    steps = walk_metrics.landings(references)
    assert [(s.foot, s.index) for s in steps] == [(1, 4), (0, 8)]
    assert steps[1].xy == pytest.approx([8 / 9, 0])
    assert walk_metrics.stepping_time(references, 0.1) == pytest.approx(0.6)  # samples 2..7
    assert walk_metrics.stepping_time(_references(np.ones((2, 5))), 0.1) == 0.0


def test_sustained_speed_is_the_best_window_mean():
    t = np.arange(0, 5, 0.01)
    com = np.zeros((len(t), 3))
    com[:, 0] = np.clip(t - 1, 0, 2) * 0.5  # 0.5 m/s from t = 1 to 3
    assert walk_metrics.sustained_speed(com, 0.01, window_s=2.0) == pytest.approx(0.5, abs=1e-3)
    assert walk_metrics.sustained_speed(com[:100], 0.01) == 0.0
