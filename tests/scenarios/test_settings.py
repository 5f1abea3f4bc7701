"""One source of defaults: diagrams/*.yaml, then --scenario FILE, then the flags given."""

import json

import pytest

from drake_carry.cli import main
from drake_carry.report.page import ReportContext
from drake_carry.report.walking import section_walk
from drake_carry.scenarios import settings
from drake_carry.scenarios.settings import load_scenario


def edit_shipped_yaml(monkeypatch, name: str, old: str, new: str) -> None:
    """Make diagrams/<name>.yaml read with `old` replaced by `new`."""
    shipped = settings.resource_text

    def edited(package: str, filename: str) -> str:
        text = shipped(package, filename)
        if filename == f"{name}.yaml":
            assert old in text
            text = text.replace(old, new)
        return text
    monkeypatch.setattr(settings, "resource_text", edited)


def run_json(argv, capsys) -> dict:
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out.strip().splitlines()[-1])


def test_a_value_edited_in_the_shipped_yaml_reaches_the_command(monkeypatch, capsys):
    edit_shipped_yaml(monkeypatch, "stand", "duration_s: 10.0", "duration_s: 0.3")
    assert run_json(["stand"], capsys)["duration_s"] == 0.3


def test_a_users_file_overrides_the_defaults_and_a_flag_overrides_the_file(tmp_path, capsys):
    user = tmp_path / "mine.yaml"
    user.write_text("duration_s: 0.5\npush_force_n: 20.0\npush_start_s: 0.3\n")
    report = run_json(["stand", "--scenario", str(user)], capsys)
    assert (report["duration_s"], report["push_n"]) == (0.5, 20.0)
    report = run_json(["stand", "--scenario", str(user), "--duration", "0.4"], capsys)
    assert (report["duration_s"], report["push_n"]) == (0.4, 20.0)


def test_a_nested_key_of_a_users_file_keeps_its_siblings(tmp_path):
    user = tmp_path / "carry.yaml"
    user.write_text("partner:\n  max_force_n: 25.0\nadmittance:\n  turn_radius_m: 0.4\n"
                    "handling:\n  lift_s: 2.0\n")
    from drake_carry.scenarios.carry import CarryScenario
    shipped = load_scenario(CarryScenario, "carry")
    mine = load_scenario(CarryScenario, "carry", user)
    assert mine.partner.max_force_n == 25.0 != shipped.partner.max_force_n
    assert mine.partner.stiffness_n_per_m == shipped.partner.stiffness_n_per_m
    assert mine.admittance.turn_radius_m == 0.4 != shipped.admittance.turn_radius_m
    assert mine.admittance.damping_n_s_per_m == shipped.admittance.damping_n_s_per_m
    assert mine.handling.lift_s == 2.0 != shipped.handling.lift_s
    assert mine.trajectory == shipped.trajectory


@pytest.mark.parametrize("command, content, named", [
    ("stand", "duration_s: 1.0\npush_forse_n: 3.0\n", "unknown key 'push_forse_n'"),
    ("stand", "duration_s: fast\n", "'duration_s' has the wrong type"),
    ("carry", "partner:\n  max_force: 10\n", "unknown key 'partner.max_force'"),
    ("walk", "gait:\n  step_height_m: [1, 2]\n", "'gait.step_height_m' has the wrong type"),
    ("follow", "- just a list\n", "expected a mapping of settings"),
])
def test_a_bad_users_file_exits_2_naming_the_key_and_writes_nothing(tmp_path, capsys, command,
                                                                    content, named):
    user = tmp_path / "bad.yaml"
    user.write_text(content)
    replay = tmp_path / "replay.html"
    assert main([command, "--scenario", str(user), "--html", str(replay)]) == 2
    error = capsys.readouterr().err
    assert named in error and str(user) in error
    assert not replay.exists()


def test_a_missing_scenario_file_is_bad_input(tmp_path, capsys):
    assert main(["walk", "--scenario", str(tmp_path / "nowhere.yaml")]) == 2
    assert "nowhere.yaml: cannot read" in capsys.readouterr().err


@pytest.mark.slow
@pytest.mark.long
def test_the_walk_yaml_sets_the_walk_of_the_command_and_of_the_report(monkeypatch, capsys,
                                                                       tmp_path, study_data):
    edit_shipped_yaml(monkeypatch, "walk", "distance_m: 2.0", "distance_m: 0.6")
    assert run_json(["walk"], capsys)["distance_m"] == pytest.approx(0.6, abs=0.03)
    section = section_walk(ReportContext(study_data, tmp_path, quick=False))
    assert section.numbers["distance_m"] == pytest.approx(0.6, abs=0.03)
    assert "--distance 0.6" in section.markdown


@pytest.mark.parametrize("line", ["w_zmp: .nan", "reach_forward_m: .inf"])
def test_a_walking_config_file_with_a_bad_number_exits_2_naming_its_key(tmp_path, capsys,
                                                                        line):
    config = tmp_path / "walking.yaml"
    config.write_text(f"period_s: 0.1\n{line}\n")
    assert main(["walk", "--config", str(config), "--json"]) == 2
    assert f"walking config {config}: {line.split(':')[0]} must be a finite number" in (
        capsys.readouterr().err)
