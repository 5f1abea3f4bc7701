import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from drake_carry.report import ReportContext
from drake_carry.report.model import section_weights
from drake_carry.report.prediction import chord_deviation, most_curved
from drake_carry.study.data import Dataset
from tests.conftest import assert_drawn_figure, straight_poses, write_durations, write_mean_file

TABLE_I = "Prediction accuracy (Table I)"
WALK_PLAN = "Walking plan (Sec. III, Fig. 8)"


def run_report(data, out, *options: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "drake_carry.cli", "report", "--data", str(data),
                           "--out", str(out), "--quick", "--json", *options],
                          capture_output=True, text=True)


def test_quick_report_on_a_synthetic_folder(tmp_path):
    data = tmp_path / "data"
    data.mkdir()
    write_mean_file(data, "d1_p4_gris_1", straight_poses([0, 0, 0], [3, 0, 0]))
    write_mean_file(data, "d1_p4_gris_2", straight_poses([3, 0.1, 0], [0, 0.1, 0]))
    write_durations(data, {"d1_p4_gris_1": 8.0, "d1_p4_gris_2": 7.0})
    weights = tmp_path / "mine.json"
    weights.write_text(json.dumps({"alpha": [0.004, 6.0, 5.0, 0.1, 1e-6],
                                   "beta": [10.0, 8.0, 15.0, 0.5]}))
    result = run_report(data, tmp_path / "report", "--weights", str(weights))
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout.strip().splitlines()[-1])
    sections = summary["sections"]
    page = (tmp_path / "report" / "report.md").read_text()
    assert "## Human-human study" in page and "## OC model against the measured means" in page
    assert "| d1_p4_gris | 0.100 | 0.000 |" in page  # forward vs reversed return: 0.1 m apart
    assert sections["Human-human study (Sec. II-A)"]["symmetry_d_xy_mean"] < 0.101
    # the weights table holds the file's weights and the OC model ran with them
    assert "| mine | 0.004 | 6 | 5 | 0.1 | 1e-06 | 10 | 8 | 15 | 0.5 |" in page
    assert "| paper (Eq. 5) | 0.00301 | 6.03 | 5.99 | 0.0863 | 1e-07 |" in page
    model = sections["OC model against the measured means (Sec. II-B, Fig. 4)"]
    assert math.isfinite(model["mine_d_xy_mean"]) and math.isfinite(model["paper_d_xy_mean"])
    assert "paper's reported values" in page and "0.12 ± 0.12" in page
    # Table I: one row in quick mode, beside the paper's
    row = sections[TABLE_I]["N0=50,N_OC=100"]
    assert row["predictions"] > 0 and 0 <= row["d_xy_mean"] < 0.2
    assert "| 50 | 100 |" in page and "0.45 ± 0.11" in page
    # walking plans with positive ZMP margins; the dynamic walk is skipped
    assert all(sections[WALK_PLAN][name]["zmp_margin_min_m"] > 0 for name in ("paper", "fast"))
    assert sections["Dynamic walk of the simulated TALOS"] == {"skipped": "quick"}
    for figure in ("model_d1_p4_gris_1.png", "prediction_d1_p4_gris_1.png",
                   "walk_plan_paper.png", "walk_plan_fast.png"):
        assert_drawn_figure(tmp_path / "report" / figure)
        assert f"({figure})" in page


def test_a_folder_lacking_durations_marks_sections_unavailable(tmp_path):
    data = tmp_path / "data"
    data.mkdir()
    write_mean_file(data, "d1_p4_gris_1", straight_poses([0, 0, 0], [3, 0, 0]))
    result = run_report(data, tmp_path / "report")
    assert result.returncode == 0, result.stderr
    sections = json.loads(result.stdout.strip().splitlines()[-1])["sections"]
    page = (tmp_path / "report" / "report.md").read_text()
    assert page.count("Unavailable:") >= 4
    assert "time_and_vel" in sections[TABLE_I]["unavailable"]
    assert "time_and_vel" in sections["Predictions along one trajectory (Fig. 7)"]["unavailable"]
    assert sections[WALK_PLAN]["paper"]["zmp_margin_min_m"] > 0  # needs no data


def test_an_unreadable_weights_file_exits_2_writing_nothing(tmp_path, synthetic_folder):
    result = run_report(synthetic_folder, tmp_path / "report", "--weights",
                        str(tmp_path / "missing.json"))
    assert result.returncode == 2 and "missing.json" in result.stderr
    assert not (tmp_path / "report").exists()


def test_weights_that_do_not_load_are_named_with_the_reason(tmp_path, synthetic_folder):
    context = ReportContext(Dataset(synthetic_folder), tmp_path, quick=True,
                            extra_weights=(str(tmp_path / "gone.json"),))
    numbers = section_weights(context).numbers
    assert numbers["paper"]["beta"] == [9.98, 7.99, 14.99, 0.42]
    assert "neither" in numbers["gone"]["unavailable"]
    assert all("alpha" in numbers[name] or "unavailable" in numbers[name]
               for name in ("fitted", "fitted-timed"))


def test_the_fig_7_trajectory_is_the_least_straight(tmp_path):
    write_mean_file(tmp_path, "d1_p4_gris_1", straight_poses([0, 0, 0], [3, 0, 0]))
    arc = straight_poses([0, 0, 0], [3, 0, 0])
    arc[:, 1] = 0.4 * np.sin(np.pi * arc[:, 0] / 3)  # 0.4 m off the chord mid-way
    write_mean_file(tmp_path, "d1_p5_gris_1", arc)
    write_durations(tmp_path, {"d1_p4_gris_1": 8.0, "d1_p5_gris_1": 8.0})
    trajectories = Dataset(tmp_path).trajectories()
    assert chord_deviation(trajectories[0]) < 1e-9
    assert abs(chord_deviation(trajectories[1]) - 0.4) < 1e-3
    assert most_curved(trajectories).name == "d1_p5_gris_1"


def test_the_readme_results_table_comes_from_the_shipped_report_run():
    from drake_carry.report.results_table import BEGIN, END, results_block

    repo = Path(__file__).resolve().parents[2]
    summary = json.loads((repo / "docs" / "results" / "report.json").read_text())
    assert not summary["quick"] and summary["data"] == "embedded"
    readme = (repo / "README.md").read_text()
    shown = BEGIN + readme.split(BEGIN, 1)[1].split(END, 1)[0] + END
    assert shown == results_block(summary["sections"])


def test_a_readme_without_the_markers_is_refused():
    from drake_carry.report.results_table import replace_block

    with pytest.raises(ValueError, match="markers"):
        replace_block("# no table here\n", {})


def test_the_shipped_cv_record_belongs_to_the_shipped_fit_and_is_reported(tmp_path,
                                                                         synthetic_folder):
    from drake_carry.report.model import section_model_cv
    from drake_carry.table_model.weights import load_weights, shipped_cv_record

    record = shipped_cv_record()
    assert load_weights("fitted-cv").as_dict() == record["weights"]
    goals = [fold["goal"] for fold in record["folds"]]
    assert goals == sorted({name.rsplit("_", 1)[0] for name in Dataset().names()})
    assert record["d_xy_mean"] == pytest.approx(np.mean([f["d_xy_mean"]
                                                         for f in record["folds"]]))
    section = section_model_cv(ReportContext(Dataset(synthetic_folder), tmp_path, quick=True))
    assert section.numbers["d_xy_mean"] == record["d_xy_mean"]
    assert all(f"| {goal} | " in section.markdown for goal in goals)
    assert "not recomputed" in section.markdown
