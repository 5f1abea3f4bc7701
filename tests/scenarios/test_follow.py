import math

import numpy as np
import pytest

from drake_carry.errors import BadInput
from drake_carry.scenarios import runner
from drake_carry.scenarios.follow import (
    FollowScenario,
    build_follow_diagram,
    follow_report,
    follow_traces,
)
from drake_carry.scenarios.replayed_role import grip_offset, moved_to_robot, slowed_to
from tests.conftest import assert_drawn_figure


def path_length(poses: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(poses[:, :2], axis=0), axis=1).sum())



def test_the_moved_trajectory_starts_the_subject_at_the_stance(study_data):
    measured = study_data.trajectory("d1_p4_gris_1")
    stance = (0.1, -0.2, 0.0)
    for side in (1, 2):
        moved = moved_to_robot(measured, side, stance)
        assert getattr(moved, f"subject{side}")[0] == pytest.approx(stance, abs=1e-12)
        # a rigid move: the grip in the table frame and the path lengths are unchanged
        assert grip_offset(moved, side) == pytest.approx(grip_offset(measured, side))
        assert path_length(moved.table) == pytest.approx(path_length(measured.table))
    forward, _, yaw = grip_offset(measured, 1)
    assert forward > 0.5 and abs(abs(yaw) - math.pi) < 0.5  # in front, facing the table


def test_a_slowed_carriage_never_moves_the_table_faster_than_asked(study_data):
    measured = study_data.trajectory("d1_p4_gris_1")
    slowed = slowed_to(measured, 0.2)
    speed = np.linalg.norm(np.gradient(slowed.table[:, :2], slowed.t, axis=0), axis=1)
    assert speed.max() == pytest.approx(0.2)
    assert slowed.duration_s > 3 * measured.duration_s  # the humans peak near 0.8 m/s
    assert slowed.table == pytest.approx(measured.table)  # the same path
    assert slowed_to(measured, 5.0) is measured






@pytest.mark.parametrize("changes", [{"robot_side": 3}, {"n0": 100, "n_oc": 100},
                                     {"settle_s": -1.0}])
def test_bad_follow_scenarios_are_rejected(changes):
    scenario = FollowScenario(**changes)
    with pytest.raises(BadInput):
        scenario.validate()


def test_an_unknown_trajectory_is_bad_input(study_data):
    with pytest.raises(BadInput, match="no trajectory"):
        build_follow_diagram(FollowScenario(trajectory="d9_nowhere_1"), study_data)


@pytest.mark.slow
@pytest.mark.long
def test_talos_follows_the_predicted_table_and_stays_up(study_data):
    scenario = FollowScenario(trajectory="d2_p7_jaune_1", robot_side=2, settle_s=2.0)
    sim, moved = build_follow_diagram(scenario, study_data)
    result = runner.run(sim, sim.duration_s)
    traces = follow_traces(scenario, moved, result)
    report = follow_report(scenario, sim, result, traces)
    assert traces.grip[0] == pytest.approx(traces.partner[0], abs=1e-9)  # starts at its grip
    assert not report["fell"] and report["qp_failures"] == 0
    assert report["predictor_failures"] == 0
    assert report["grip_gap_final_m"] < 0.3  # caught up once the table stopped
    assert report["distance_m"] > 3.5


def test_follow_cli_rejects_n0_not_below_noc(capsys):
    from drake_carry.cli import main

    assert main(["follow", "--n0", "200", "--noc", "100"]) == 2
    assert "n0" in capsys.readouterr().err


@pytest.mark.slow
@pytest.mark.long
def test_follow_cli_writes_its_csv_and_plot(study_data, tmp_path):
    from drake_carry.cli import main
    from drake_carry.commands.follow import CSV_COLUMNS

    csv, plots = tmp_path / "follow.csv", tmp_path / "plots"
    assert main(["follow", "--trajectory", "d2_p7_jaune_1", "--noc", "100", "--csv", str(csv),
                 "--plots", str(plots), "--json"]) == 0
    header, *rows = csv.read_text().splitlines()
    assert header.split(",") == list(CSV_COLUMNS) and len(rows) > 8000
    assert_drawn_figure(plots / "follow.png")
