import numpy as np
import pytest

from drake_carry.study import analysis
from drake_carry.study.data import Dataset
from tests.conftest import straight_poses, write_durations, write_mean_file


@pytest.fixture
def goal_folder(tmp_path):
    """One goal: forward along x with the heading across the path (pi/2), and a
    return path 0.1 m to the side."""
    forward = straight_poses([0, 0, np.pi / 2], [3, 0, np.pi / 2])
    backward = (forward + np.array([0.0, 0.1, 0.0]))[::-1]
    write_mean_file(tmp_path, "d1_p4_gris_1", forward)
    write_mean_file(tmp_path, "d1_p4_gris_2", backward)
    write_durations(tmp_path, {"d1_p4_gris_1": 8.0, "d1_p4_gris_2": 6.0})
    return tmp_path


def test_forward_return_symmetry_is_the_side_shift(goal_folder):
    [symmetry] = analysis.forward_return_symmetry(Dataset(goal_folder))
    assert symmetry.goal == "d1_p4_gris"
    assert symmetry.d_xy == pytest.approx(0.1, rel=1e-3)
    assert symmetry.d_theta == pytest.approx(0.0, abs=1e-9)


def test_a_table_carried_across_its_heading_is_orthogonal(goal_folder):
    table = analysis.holonomy(Dataset(goal_folder)).set_index("trajectory")
    assert table.loc["d1_p4_gris_1", "max_offset_rad"] == pytest.approx(np.pi / 2, abs=1e-6)
    assert table.loc["d1_p4_gris_1", "oblique_fraction"] == 1.0


def test_durations_table_matches_the_files(goal_folder):
    table = analysis.durations_table(Dataset(goal_folder)).set_index("trajectory")
    assert table.loc["d1_p4_gris_2", "duration_s_mean"] == 6.0
    assert table.loc["d1_p4_gris_1", "duration_s_count"] == 1


def test_leader_groups_absent_give_an_empty_table(goal_folder):
    assert analysis.leader_differences(Dataset(goal_folder)).empty


def test_study_data_leader_groups(study_data):
    table = analysis.leader_differences(study_data)
    forward = {name for name in study_data.names() if name.endswith("_1")}
    assert set(table.trajectory) == forward  # return files have no leader split
    assert (table.d_xy > 0).all()
