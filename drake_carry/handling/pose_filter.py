"""What TALOS makes of a late, noisy table-pose stream (a motion-capture system's, as the
`noisy-pose` fault gives it): a constant-velocity Kalman filter per axis, run forward
to the present.

Per axis (x, y in m; theta in rad), the state is the pose and its rate at the instant a
sample measured, `delay_s` before it arrived. Between samples, T = 1 / rate_hz apart,
the model is x' = A x + w with A = [[1, T], [0, 1]] and w a white acceleration of
standard deviation `accel` (Q = accel^2 [[T^4/4, T^3/2], [T^3/2, T^2]]); a sample is the
pose plus white noise of standard deviation `noise` (R = noise^2). The steady-state gain
K = P H^T / (H P H^T + R), with P the discrete Riccati equation's a-priori covariance
and H = [1, 0], corrects each prediction by K times the innovation (wrapped for theta).
The estimate at time t is the pose plus the rate times the time since the last sample
measured, t - t_sample + delay_s: the stream's latency and its sample-and-hold taken
out, the noise filtered at the cost of a lag set by `accel` against `noise`.
"""

import dataclasses

import numpy as np
import scipy.linalg

from drake_carry.errors import require_nonnegative
from drake_carry.geometry import wrap_angle


@dataclasses.dataclass
class PoseFilterSettings:
    """The stream as TALOS's perception is told it is (a motion-capture system's data
    sheet) and how fast the table may change its speed (the scenario's `pose_filter:`)."""

    enabled: bool = True             # False: TALOS reads the stream as it comes
    rate_hz: float = 100.0
    delay_s: float = 0.03
    noise_m: float = 0.005           # standard deviation, x and y
    noise_rad: float = 0.01          # standard deviation, theta
    accel_mps2: float = 2.0          # the table's white acceleration, standard deviation
    angular_accel_rad_s2: float = 4.0

    def validate(self) -> "PoseFilterSettings":
        """Raise ValueError naming the first setting out of its range; returns self."""
        require_nonnegative(self, "pose_filter", positive=(
            "rate_hz", "noise_m", "noise_rad", "accel_mps2", "angular_accel_rad_s2"))
        return self

    @property
    def period_s(self) -> float:
        return 1.0 / self.rate_hz


def steady_state_gain(period_s: float, noise: float, accel: float) -> np.ndarray:
    """The constant-velocity filter's steady-state Kalman gain (2: on the value, on its
    rate) for samples `period_s` apart with white noise `noise` and white acceleration
    `accel` (both standard deviations)."""
    T = period_s
    A = np.array([[1.0, T], [0.0, 1.0]])
    H = np.array([[1.0, 0.0]])
    Q = accel**2 * np.array([[T**4 / 4, T**3 / 2], [T**3 / 2, T**2]])
    P = scipy.linalg.solve_discrete_are(A.T, H.T, Q, np.array([[noise**2]]))
    return (P @ H.T / (H @ P @ H.T + noise**2)).ravel()


class PoseStreamFilter:
    """The filter of `settings`. A state is 6 numbers: the pose (x, y, theta) and its
    rate (vx, vy, omega) when the last sample measured."""

    def __init__(self, settings: PoseFilterSettings) -> None:
        self.settings = settings.validate()
        T = settings.period_s
        xy = steady_state_gain(T, settings.noise_m, settings.accel_mps2)
        theta = steady_state_gain(T, settings.noise_rad, settings.angular_accel_rad_s2)
        self._gain_pose = np.array([xy[0], xy[0], theta[0]])
        self._gain_rate = np.array([xy[1], xy[1], theta[1]])

    @staticmethod
    def at_rest(pose: np.ndarray) -> np.ndarray:
        """The state of a table standing still at `pose`."""
        return np.concatenate([pose, np.zeros(3)])

    def update(self, state: np.ndarray, sample: np.ndarray) -> np.ndarray:
        """The state after the next sample (one period after the last)."""
        pose, rate = state[:3], state[3:]
        predicted = pose + self.settings.period_s * rate
        innovation = sample - predicted
        innovation[2] = wrap_angle(innovation[2])
        return np.concatenate([predicted + self._gain_pose * innovation,
                               rate + self._gain_rate * innovation])

    def estimate(self, state: np.ndarray, since_sample_s: float) -> np.ndarray:
        """The pose now, `since_sample_s` after the last sample arrived."""
        return state[:3] + (since_sample_s + self.settings.delay_s) * state[3:]
