"""`drake-carry assess-prediction` and the assessment it runs."""

import json

import numpy as np
import pytest

from drake_carry.cli import main
from drake_carry.scenarios.prediction_assessment import (
    PAPER_TABLE_I,
    record_predictions,
    score,
    table_i_markdown,
)
from drake_carry.study.data import Dataset
from drake_carry.systems.prediction_recorder import PredictionRecord
from drake_carry.systems.table_predictor import PredictorStatus
from drake_carry.table_model.prediction import PredictedPath, PredictionSettings
from drake_carry.table_model.weights import PAPER_WEIGHTS
from tests.conftest import assert_drawn_figure, synthetic_trajectory

CONTRACT_KEYS = {"n0", "noc", "predictions", "d_xy_mean", "d_xy_std", "d_theta_mean",
                 "d_theta_std", "d_pred_mean", "d_pred_std", "solve_ms_median", "solve_ms_p95"}


def last_json(capsys) -> dict:
    return json.loads(capsys.readouterr().out.strip().splitlines()[-1])


def test_contract_keys_and_plot_on_a_synthetic_folder(synthetic_folder, tmp_path, capsys):
    status = main(["assess-prediction", "--n0", "10", "--noc", "30", "--data",
                   str(synthetic_folder), "--plots", str(tmp_path), "--json"])
    assert status == 0
    report = last_json(capsys)
    assert CONTRACT_KEYS <= set(report)
    # predictions exist for k = 9 .. 498; the last ones, where the table brakes and the
    # constant-speed prediction passes the end within 16 samples, are not scored
    assert 400 < report["predictions"] <= 484 - 9 + 1 and report["failures"] == 0
    assert report["d_xy_mean"] < 0.02 and report["d_theta_mean"] < 0.01  # a straight line
    assert_drawn_figure(tmp_path / "prediction_d1_p4_gris_1.png")


@pytest.mark.parametrize("n0, noc", [("50", "50"), ("60", "40"), ("1", "10")])
def test_bad_sizes_exit_2(n0, noc, synthetic_folder, capsys):
    assert main(["assess-prediction", "--n0", n0, "--noc", noc,
                 "--data", str(synthetic_folder)]) == 2
    assert "--n" in capsys.readouterr().err


def test_unknown_data_exits_2(tmp_path, capsys):
    assert main(["assess-prediction", "--n0", "10", "--noc", "20",
                 "--data", str(tmp_path / "missing")]) == 2
    assert "does not exist" in capsys.readouterr().err


def record(trajectory, k: int, poses: np.ndarray) -> PredictionRecord:
    path = PredictedPath(t=trajectory.t[k] + trajectory.dt * np.arange(len(poses)), poses=poses)
    return PredictionRecord(t=path.t[0], path=path, status=np.array([1, 0, 1.0]))


def test_score_cuts_the_future_where_the_recording_ends(synthetic_folder):
    trajectory = Dataset(synthetic_folder).trajectories()[0]
    k = 470  # 30 samples left; the prediction holds the end pose 15 samples more
    poses = np.vstack([trajectory.table[k:], np.repeat(trajectory.table[-1:], 15, axis=0)])
    result = score(record(trajectory, k, poses), trajectory)
    assert result.sample == k and result.d_xy == pytest.approx(0.0, abs=1e-9)
    assert result.d_theta == 0.0 and result.d_xy_time == pytest.approx(0.0, abs=1e-12)
    assert result.d_xy_span == pytest.approx(0.0, abs=1e-9)


def test_score_skips_a_future_too_short_to_compare(synthetic_folder):
    trajectory = Dataset(synthetic_folder).trajectories()[0]
    assert score(record(trajectory, 495, trajectory.table[495:]), trajectory) is None


def test_an_overshooting_prediction_is_cut_where_it_passes_the_measured_end(synthetic_folder):
    """Straight ahead at the right heading, but too far: the authors' d_xy forgives the
    overshoot (path shape), the time-span distances do not."""
    trajectory = Dataset(synthetic_folder).trajectories()[0]
    k = 300
    future = trajectory.table[k:]
    overshoot = np.column_stack([np.linspace(future[0, 0], 4.0, 150), np.zeros((150, 2))])
    result = score(record(trajectory, k, overshoot), trajectory)
    assert result.d_xy < 0.01
    assert result.d_xy_time > 0.2


def test_markdown_table_labels_the_paper_values():
    row = {f"{name}_{statistic}": 0.01 for statistic in ("mean", "std")
           for name in ("d_xy", "d_xy_span", "d_xy_time", "d_theta", "d_pred")}
    row["solve_ms_median"] = 1.25
    text = table_i_markdown([dict(row, n0=n0, noc=noc) for n0, noc in PAPER_TABLE_I])
    assert "paper d_xy (m)" in text and "0.45 ± 0.11" in text and len(text.splitlines()) == 5
    assert "| 1.25 |" in text


@pytest.mark.slow
def test_table_runs_the_three_paper_rows(synthetic_folder, capsys):
    assert main(["assess-prediction", "--n0", "50", "--noc", "100", "--table", "--json",
                 "--data", str(synthetic_folder)]) == 0
    output = capsys.readouterr().out
    report = json.loads(output.strip().splitlines()[-1])
    assert [(row["n0"], row["noc"]) for row in report["table"]] == list(PAPER_TABLE_I)
    assert "| 50 | 200 |" in output


def test_the_replay_diagram_records_one_prediction_per_sample():
    trajectory = synthetic_trajectory()
    settings = PredictionSettings(n0=10, n_oc=30, step=trajectory.dt)
    records = record_predictions(trajectory, settings, PAPER_WEIGHTS)
    ok = [r for r in records if r.status[0] == PredictorStatus.OK]
    assert len(records) == 119 and len(ok) == 119 - 9
    for j, record in enumerate(ok[:5]):  # the prediction made at sample 9 + j
        assert record.path.t[0] == pytest.approx(trajectory.t[9 + j])
        np.testing.assert_allclose(record.path.poses[0, :2], trajectory.table[9 + j, :2],
                                   atol=5e-3)
