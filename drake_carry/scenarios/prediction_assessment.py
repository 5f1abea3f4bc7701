"""Assessing the table predictor on measured trajectories (the paper's Table I).

Each mean trajectory is replayed in a Drake Diagram, TrajectoryReplay -> TablePredictor
-> PredictionRecorder, with one prediction node per dataset sample (T_OC = the sample
spacing). Every fresh prediction, made at sample k, is compared with the measured
future from sample k on, three ways:

- `d_xy`, `d_theta`: the authors' way (their compute_dist_prediction): the prediction
  and the measured rest of the trajectory cut to the stretch both cover along the main
  axis of travel (`metrics.travel_overlap`), positions resampled evenly along their
  length (path shape), headings by index;
- `d_xy_span`, `d_theta_span`: both cut to the prediction's time span instead, samples
  k .. k + N_OC - N0 (and the recording's end), positions along their length;
- `d_xy_time`: that time span point by point (sample j of the prediction against k + j);
- `d_pred`: distance between the first and the last predicted point (uncut).

Predictions whose overlap is shorter than `MIN_OVERLAP` samples (at the very end of a
trajectory) are not scored, as in the authors' assessment.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_carry.study.data import MeanTrajectory
from drake_carry.study.distances import d_theta, d_xy, d_xy_time, travel_overlap
from drake_carry.sweep.engine import Engine, SerialEngine
from drake_carry.systems.prediction_recorder import PredictionRecord, PredictionRecorder
from drake_carry.systems.table_predictor import PredictorStatus, TablePredictor
from drake_carry.systems.trajectory_replay import TrajectoryReplay
from drake_carry.table_model.prediction import PredictedPath, PredictionSettings
from drake_carry.table_model.weights import CostWeights

PAPER_TABLE_I = {  # (N0, N_OC): (d_xy, d_theta, d_pred), mean and std, on individual trials
    (25, 100): ((0.08, 0.07), (0.08, 0.09), (0.74, 0.32)),
    (50, 100): ((0.04, 0.02), (0.04, 0.02), (0.45, 0.11)),
    (50, 200): ((0.07, 0.07), (0.07, 0.06), (0.76, 0.37)),
}


MIN_OVERLAP = 16  # samples


@dataclass(frozen=True)
class PredictionScore:
    """The distances of one prediction made at `sample` of `trajectory`."""

    trajectory: str
    sample: int
    d_xy: float
    d_theta: float
    d_xy_span: float
    d_theta_span: float
    d_xy_time: float
    d_pred: float
    solve_ms: float


def settings_for(trajectory: MeanTrajectory, n0: int, n_oc: int) -> PredictionSettings:
    """Prediction settings with one node per sample of `trajectory`."""
    return PredictionSettings(n0=n0, n_oc=n_oc, step=trajectory.dt)


def replay_diagram(trajectory: MeanTrajectory, settings: PredictionSettings,
                   weights: CostWeights):
    """The Diagram TrajectoryReplay -> TablePredictor -> PredictionRecorder, and its parts."""
    builder = DiagramBuilder()
    replay = builder.AddNamedSystem("replay", TrajectoryReplay(trajectory))
    predictor = builder.AddNamedSystem("predictor", TablePredictor(settings, weights))
    recorder = builder.AddNamedSystem("recorder", PredictionRecorder(settings.step))
    builder.Connect(replay.GetOutputPort("table_pose"), predictor.GetInputPort("table_pose"))
    builder.Connect(predictor.GetOutputPort("predicted_path"),
                    recorder.GetInputPort("predicted_path"))
    builder.Connect(predictor.GetOutputPort("status"), recorder.GetInputPort("status"))
    return builder.Build(), predictor, recorder


def record_predictions(trajectory: MeanTrajectory, settings: PredictionSettings,
                       weights: CostWeights) -> list[PredictionRecord]:
    """Run the replay Diagram over the whole trajectory; every record of the recorder."""
    diagram, _, recorder = replay_diagram(trajectory, settings, weights)
    simulator = Simulator(diagram)
    simulator.Initialize()
    simulator.AdvanceTo(trajectory.duration_s)
    return recorder.records(simulator.get_context())


def fresh_predictions(records: list[PredictionRecord]) -> list[PredictionRecord]:
    """The records showing a prediction made by the update just before them."""
    return [r for r in records if r.status[0] == PredictorStatus.OK]


def sample_of(path: PredictedPath, trajectory: MeanTrajectory) -> int:
    return int(round((path.t[0] - trajectory.t[0]) / trajectory.dt))


def prediction_window(trajectory: MeanTrajectory, records: list[PredictionRecord], sample: int,
                      n0: int) -> tuple[np.ndarray, np.ndarray]:
    """The `n0` measured poses fitted and the path predicted by the prediction made at
    `sample` of `trajectory` (one of `records`, the trajectory's)."""
    record = next(r for r in fresh_predictions(records) if sample_of(r.path, trajectory) == sample)
    return trajectory.table[sample - n0 + 1:sample + 1], record.path.poses


def score(record: PredictionRecord, trajectory: MeanTrajectory) -> PredictionScore | None:
    """The distances of one prediction; None if the paths overlap on too few samples."""
    k = sample_of(record.path, trajectory)
    future = trajectory.table[k:]
    span = min(len(record.path.poses), len(future))
    n_predicted, n_measured = travel_overlap(record.path.poses, future)
    if min(n_predicted, n_measured, span) < MIN_OVERLAP:
        return None
    predicted, measured = record.path.poses[:n_predicted], future[:n_measured]
    predicted_span, real_span = record.path.poses[:span], future[:span]
    return PredictionScore(
        trajectory=trajectory.name, sample=k, d_xy=d_xy(predicted, measured),
        d_theta=d_theta(predicted[:, 2], measured[:, 2]),
        d_xy_span=d_xy(predicted_span, real_span),
        d_theta_span=d_theta(predicted_span[:, 2], real_span[:, 2]),
        d_xy_time=d_xy_time(predicted_span, real_span),
        d_pred=record.path.d_pred, solve_ms=float(record.status[2]))


def _recorded(task: tuple[MeanTrajectory, int, int, CostWeights]) -> list[PredictionRecord]:
    trajectory, n0, n_oc, weights = task
    return record_predictions(trajectory, settings_for(trajectory, n0, n_oc), weights)


def assess(trajectories: list[MeanTrajectory], n0: int, n_oc: int, weights: CostWeights,
           engine: Engine | None = None
           ) -> tuple[dict, list[PredictionScore], dict[str, list[PredictionRecord]]]:
    """Table I on `trajectories`: the summary, every score and every trajectory's records.
    The trajectories' replays run on `engine` (default: in this process)."""
    scores, records, failures = [], {}, 0
    recorded = (engine or SerialEngine()).map(
        _recorded, [(trajectory, n0, n_oc, weights) for trajectory in trajectories])
    for trajectory, trajectory_records in zip(trajectories, recorded):
        records[trajectory.name] = trajectory_records
        failures += int(max((r.status[1] for r in records[trajectory.name]), default=0))
        scores += [s for s in (score(r, trajectory)
                               for r in fresh_predictions(records[trajectory.name])) if s]
    return summarise(scores, n0, n_oc, failures, len(trajectories)), scores, records


def summarise(scores: list[PredictionScore], n0: int, n_oc: int, failures: int,
              n_trajectories: int) -> dict:
    """The report: means and standard deviations over all predictions, solve times."""
    def column(name: str) -> np.ndarray:
        return np.array([getattr(s, name) for s in scores], dtype=float)

    report = {"n0": n0, "noc": n_oc, "predictions": len(scores), "failures": failures,
              "trajectories": n_trajectories}
    for name in ("d_xy", "d_theta", "d_xy_span", "d_theta_span", "d_xy_time", "d_pred"):
        values = column(name)
        report[f"{name}_mean"] = float(values.mean()) if len(values) else float("nan")
        report[f"{name}_std"] = float(values.std()) if len(values) else float("nan")
    times = column("solve_ms")
    report["solve_ms_median"] = float(np.median(times)) if len(times) else float("nan")
    report["solve_ms_p95"] = float(np.percentile(times, 95)) if len(times) else float("nan")
    return report


def table_i_markdown(rows: list[dict]) -> str:
    """Our Table I rows (`summarise` reports) beside the paper's, whose values were
    computed on individual trials."""
    def pm(mean: float, std: float) -> str:
        return f"{mean:.3f} ± {std:.3f}"

    lines = ["| N0 | N_OC | d_xy (m) | d_theta (rad) | d_xy_span (m) | d_xy_time (m) "
             "| d_pred (m) | solve median (ms) | paper d_xy (m) | paper d_theta (rad) "
             "| paper d_pred (m) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        paper = PAPER_TABLE_I[(row["n0"], row["noc"])]
        lines.append(
            f"| {row['n0']} | {row['noc']} | {pm(row['d_xy_mean'], row['d_xy_std'])} "
            f"| {pm(row['d_theta_mean'], row['d_theta_std'])} "
            f"| {pm(row['d_xy_span_mean'], row['d_xy_span_std'])} "
            f"| {pm(row['d_xy_time_mean'], row['d_xy_time_std'])} "
            f"| {pm(row['d_pred_mean'], row['d_pred_std'])} | {row['solve_ms_median']:.2f} "
            + "".join(f"| {m:.2f} ± {s:.2f} " for m, s in paper) + "|")
    return "\n".join(lines)
