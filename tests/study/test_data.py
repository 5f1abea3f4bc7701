import json
import pickle
import zipfile
from importlib import resources

import numpy as np
import pytest

from drake_carry.errors import BadInput
from drake_carry.study import packing
from drake_carry.study.data import DATA_ENV_VAR, EMBEDDED, EMBEDDED_ARCHIVE, Dataset


def test_the_embedded_copy_holds_every_trajectory(study_data):
    data = study_data
    assert data.label == EMBEDDED
    names = data.names()
    assert len(names) == 14 and "d1_p4_gris_1" in names and "d3_p7_gris_2" in names
    trajectory = data.trajectory("d1_p4_gris_1")
    assert trajectory.table.shape == (500, 3)
    assert trajectory.leader == "all"
    # the representative group is the one averaging the most trials
    frame = data.frame
    groups = frame[(frame.trajectory == "d1_p4_gris_1") & (frame.entity == "table")
                   & (frame.leader == "all")]
    assert trajectory.n_trials == groups.n_trials.max() == 44
    assert 3.0 < trajectory.duration_s < 16.0
    assert trajectory.t[-1] == pytest.approx(trajectory.duration_s)


def test_tidy_frame_has_every_entity_and_leader(study_data):
    frame = study_data.frame
    assert set(frame.entity) == {"table", "subject1", "subject2"}
    assert set(frame.leader) == {"all", "subject1", "subject2", "both"}
    assert set(frame.direction) == {"forward", "return"}
    assert (frame.groupby(["trajectory", "entity", "leader", "orientation_group"])
            .size().eq(500).all())


def test_subject_offsets_are_in_the_table_frame(study_data):
    offsets = study_data.subject_offsets()
    assert offsets["subject1_forward"].shape == (500, 3)
    # the subjects stand on opposite sides of the table
    assert np.sign(offsets["subject1_forward"][0, 0]) != np.sign(offsets["subject2_forward"][0, 0])


def test_the_embedded_copy_equals_the_shared_folder(study_data, shared_folder):
    shared = Dataset(shared_folder)
    assert study_data.names() == shared.names()
    numbers = ["t", "x", "y", "theta"]
    embedded, measured = study_data.frame, shared.frame
    np.testing.assert_allclose(embedded[numbers], measured[numbers], rtol=0, atol=1e-6)
    assert embedded.drop(columns=numbers).equals(measured.drop(columns=numbers))
    np.testing.assert_allclose(study_data.durations.drop(columns=["trajectory", "leader", "pair"]),
                               shared.durations.drop(columns=["trajectory", "leader", "pair"]),
                               rtol=0, atol=1e-6)
    assert study_data.durations.pair.equals(shared.durations.pair)
    for key, offsets in shared.subject_offsets().items():
        np.testing.assert_allclose(study_data.subject_offsets()[key], offsets, rtol=0, atol=1e-6)


def test_packing_the_shared_folder_rebuilds_the_shipped_archive(shared_folder, tmp_path):
    shipped = resources.files("drake_carry.resources").joinpath(*EMBEDDED_ARCHIVE).read_bytes()
    size = packing.pack(shared_folder, tmp_path / "carriage.zip")
    assert (tmp_path / "carriage.zip").read_bytes() == shipped
    assert size == len(shipped) <= 3_000_000


def test_packing_numbers_the_pairs_and_keeps_the_layout(synthetic_folder, tmp_path):
    content = {"Alice": {"d1_p4_gris_1": {"Duration (s)": 8.0, "Mean_velocity (m.s^-1)": 0.5}},
               "Bob": {"d1_p4_gris_1": {"Duration (s)": 6.0, "Mean_velocity (m.s^-1)": 0.6}}}
    (synthetic_folder / "time_and_vel_sub1_2_leader.json").write_text(json.dumps(content))
    packing.pack(synthetic_folder, tmp_path / "packed.zip")
    with zipfile.ZipFile(tmp_path / "packed.zip") as packed:
        durations = json.loads(packed.read("time_and_vel_sub1_2_leader.json"))
        assert list(durations) == ["pair_01", "pair_02"]
        assert set(packed.namelist()) == {"d1_p4_gris_1_mean.json",
                                          "time_and_vel_sub1_2_leader.json"}


def test_data_comes_from_the_flag_then_the_environment_then_the_package(synthetic_folder,
                                                                         monkeypatch):
    monkeypatch.setenv(DATA_ENV_VAR, str(synthetic_folder))
    assert Dataset().names() == ["d1_p4_gris_1"]
    assert Dataset().label == str(synthetic_folder)
    monkeypatch.setenv(DATA_ENV_VAR, "")
    assert Dataset().label == EMBEDDED and len(Dataset().names()) == 14


def test_messages_name_the_embedded_copy_not_a_path(study_data):
    with pytest.raises(BadInput, match=r"^no trajectory 'd9_p9_gris_1' .* in embedded data"):
        study_data.trajectory("d9_p9_gris_1")


def test_synthetic_folder_with_one_file_loads(synthetic_folder):
    data = Dataset(synthetic_folder)
    assert data.names() == ["d1_p4_gris_1"]
    trajectory = data.trajectories()[0]
    assert trajectory.duration_s == 8.0
    np.testing.assert_allclose(trajectory.table[-1], [3.0, 0.0, 0.0])


def test_folder_without_trajectory_files_is_bad_input(tmp_path):
    with pytest.raises(BadInput, match="no trajectory files"):
        Dataset(tmp_path)


def test_missing_folder_is_bad_input(tmp_path):
    with pytest.raises(BadInput, match="does not exist"):
        Dataset(tmp_path / "nowhere")


def test_truncated_json_names_the_file(synthetic_folder):
    path = synthetic_folder / "d1_p4_gris_1_mean.json"
    path.write_text(path.read_text()[:1000])
    with pytest.raises(BadInput, match="d1_p4_gris_1_mean.json: malformed JSON"):
        Dataset(synthetic_folder).trajectories()


def test_missing_field_names_the_file_and_the_field(synthetic_folder):
    path = synthetic_folder / "d1_p4_gris_1_mean.json"
    content = json.loads(path.read_text())
    del content["Trajectoires_Moyennes"]["Table"]["All data"]["Orientation_Table_End : 0.0"]["x"]
    path.write_text(json.dumps(content))
    with pytest.raises(BadInput, match=r"d1_p4_gris_1_mean.json: missing field 'x' in 'Table/All"):
        Dataset(synthetic_folder).trajectories()


def test_unknown_trajectory_lists_the_available_ones(synthetic_folder):
    with pytest.raises(BadInput, match="available: d1_p4_gris_1"):
        Dataset(synthetic_folder).trajectory("d9_p9_gris_1")


def test_missing_duration_is_bad_input(synthetic_folder):
    (synthetic_folder / "time_and_vel_sub1_2_leader.json").unlink()
    with pytest.raises(BadInput, match="no duration for 'd1_p4_gris_1'"):
        Dataset(synthetic_folder).trajectories()


def test_a_dataset_pickles_as_where_it_reads_from(study_data, synthetic_folder):
    for data in (study_data, Dataset(synthetic_folder)):
        copy = pickle.loads(pickle.dumps(data))
        assert copy.label == data.label and copy.names() == data.names()
        np.testing.assert_array_equal(copy.trajectory(data.names()[0]).table,
                                      data.trajectory(data.names()[0]).table)
