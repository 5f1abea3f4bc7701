import numpy as np
import pytest

from drake_carry.handling.pose_filter import PoseFilterSettings, PoseStreamFilter, steady_state_gain

SETTINGS = PoseFilterSettings()


def _stream(truth, rng, settings=SETTINGS):
    """Samples of `truth(t)` every period, `delay_s` late, with the data sheet's noise."""
    times = np.arange(0.0, 6.0, settings.period_s)
    noise = rng.normal(size=(len(times), 3)) * [settings.noise_m, settings.noise_m,
                                               settings.noise_rad]
    return times, np.array([truth(t - settings.delay_s) for t in times]) + noise


def _filtered(times, samples, settings=SETTINGS):
    """The filter's estimate half a period after each sample arrives."""
    kalman = PoseStreamFilter(settings)
    state = PoseStreamFilter.at_rest(samples[0])
    estimates = []
    for sample in samples:
        state = kalman.update(state, sample)
        estimates.append(kalman.estimate(state, 0.5 * settings.period_s))
    return np.array(estimates)


def test_the_gain_is_the_riccati_recursions_limit():
    T, noise, accel = 0.01, 0.005, 2.0
    A = np.array([[1.0, T], [0.0, 1.0]])
    Q = accel**2 * np.array([[T**4 / 4, T**3 / 2], [T**3 / 2, T**2]])
    P = np.eye(2)
    for _ in range(5000):  # predict, then correct, until it no longer changes
        P = A @ P @ A.T + Q
        K = P[:, 0] / (P[0, 0] + noise**2)
        P = P - np.outer(K, P[0])
    np.testing.assert_allclose(steady_state_gain(T, noise, accel), K, rtol=1e-6)


def test_a_steady_motion_is_tracked_to_the_present_without_lag():
    velocity = np.array([0.4, -0.2, 0.3])
    times, samples = _stream(lambda t: velocity * t, np.random.default_rng(0),
                             PoseFilterSettings(noise_m=1e-9, noise_rad=1e-9))
    estimates = _filtered(times, samples)
    truth = velocity * (times + 0.5 * SETTINGS.period_s)[:, None]
    np.testing.assert_allclose(estimates[-50:], truth[-50:], atol=1e-6)


def test_a_carried_table_is_estimated_better_than_the_raw_stream():
    def truth(t):  # speeding up to 0.5 m/s, swaying 1 cm at a 1 Hz step rate, turning
        s = 0.5 * (t - np.sin(t))
        return np.array([s, 0.01 * np.sin(2 * np.pi * t), 0.2 * np.sin(0.5 * t)])

    times, samples = _stream(truth, np.random.default_rng(1))
    now = times + 0.5 * SETTINGS.period_s
    true_now = np.array([truth(t) for t in now])
    raw = np.sqrt(np.mean((samples - true_now)[100:] ** 2, axis=0))
    filtered = np.sqrt(np.mean((_filtered(times, samples) - true_now)[100:] ** 2, axis=0))
    assert np.all(filtered < 0.8 * raw), (filtered, raw)
    assert np.all(filtered[:2] < 0.004) and filtered[2] < 0.008


def test_the_heading_is_filtered_across_the_half_turn():
    times, samples = _stream(lambda t: np.array([0.0, 0.0, np.pi - 0.1 + 0.1 * t]),
                             np.random.default_rng(2))
    samples[:, 2] = np.angle(np.exp(1j * samples[:, 2]))  # wrapped to (-pi, pi]
    estimates = _filtered(times, samples)
    truth = np.pi - 0.1 + 0.1 * (times + 0.5 * SETTINGS.period_s)
    error = np.angle(np.exp(1j * (estimates[:, 2] - truth)))
    assert np.max(np.abs(error[100:])) < 0.03


@pytest.mark.parametrize("key, value", [("noise_m", 0.0), ("rate_hz", -1.0),
                                        ("delay_s", float("nan"))])
def test_bad_settings_are_named(key, value):
    with pytest.raises(ValueError, match=f"pose_filter.{key}"):
        PoseFilterSettings(**{key: value}).validate()
