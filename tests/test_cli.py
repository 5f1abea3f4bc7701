import json
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import assert_drawn_figure


def run_cli(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "drake_carry.cli", *args],
                          capture_output=True, text=True, env=env)


def last_json(result: subprocess.CompletedProcess) -> dict:
    return json.loads(result.stdout.strip().splitlines()[-1])


def test_unknown_subcommand_exits_2():
    result = run_cli("no-such-command")
    assert result.returncode == 2
    assert "invalid choice" in result.stderr


def test_generate_prints_the_contract_keys_and_writes_csv(tmp_path):
    csv = tmp_path / "out" / "trajectory.csv"
    result = run_cli("generate", "--start", "0", "0", "0", "--goal", "3", "0", "1.57",
                     "--csv", str(csv), "--json")
    assert result.returncode == 0, result.stderr
    report = last_json(result)
    assert report["success"] is True
    assert {"success", "t_final", "final_pose", "solve_time_s"} <= set(report)
    assert report["goal_error_m"] < 0.05
    lines = csv.read_text().splitlines()
    assert lines[0] == "t,x,y,theta,v_f,v_o,omega"
    assert len(lines) == 52


def test_generate_holds_the_weights_rests_before_and_after_the_motion(tmp_path):
    weights = tmp_path / "rested.json"
    weights.write_text(json.dumps({"alpha": [3.01e-3, 6.03, 5.99, 8.63e-2, 1e-7],
                                   "beta": [9.98, 7.99, 14.99, 0.42], "rest_s": [0.4, 0.9]}))
    csv = tmp_path / "trajectory.csv"
    result = run_cli("generate", "--start", "0", "0", "0", "--goal", "3", "0", "1.57",
                     "--weights", str(weights), "--csv", str(csv), "--json")
    assert result.returncode == 0, result.stderr
    report = last_json(result)
    assert report["rest_s"] == [0.4, 0.9]
    assert report["t_final"] == pytest.approx(report["motion_s"] + 1.3)
    times = [float(line.split(",")[0]) for line in csv.read_text().splitlines()[1:]]
    assert times[0] == pytest.approx(0.4) and times[-1] == pytest.approx(0.4 + report["motion_s"])


@pytest.mark.parametrize("args, message", [
    (["--start", "0", "nan", "0", "--goal", "3", "0", "0"], "--start must be three finite"),
    (["--start", "0", "0", "--goal", "3", "0", "0"], "expected 3 argument"),
    (["--start", "0", "0", "0", "--goal", "3", "0", "0", "--weights", "nope"], "--weights"),
])
def test_generate_bad_input_exits_2_with_one_line(args, message, tmp_path):
    csv = tmp_path / "never.csv"
    result = run_cli("generate", *args, "--csv", str(csv))
    assert result.returncode == 2
    assert message in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert not csv.exists()


def test_compare_on_a_folder_without_trajectories_exits_2(tmp_path):
    result = run_cli("compare", "--data", str(tmp_path))
    assert result.returncode == 2
    assert "no trajectory files" in result.stderr


def test_compare_on_a_truncated_file_exits_2(synthetic_folder):
    path = synthetic_folder / "d1_p4_gris_1_mean.json"
    path.write_text(path.read_text()[:500])
    result = run_cli("compare", "--data", str(synthetic_folder))
    assert result.returncode == 2
    assert "d1_p4_gris_1_mean.json: malformed JSON" in result.stderr


def test_compare_on_a_synthetic_folder(synthetic_folder, tmp_path):
    result = run_cli("compare", "--data", str(synthetic_folder), "--plots",
                     str(tmp_path / "plots"), "--json")
    assert result.returncode == 0, result.stderr
    report = last_json(result)
    assert [row["trajectory"] for row in report["rows"]] == ["d1_p4_gris_1"]
    assert report["d_xy_mean"] < 0.05  # a straight 3 m carry: the model goes straight
    assert_drawn_figure(tmp_path / "plots" / "d1_p4_gris_1.png")


def test_the_json_stays_the_last_line_when_stdout_is_a_pipe(tmp_path):
    """C solvers' notices buffered by the pipe must not land after the JSON object."""
    command = Path(sys.executable).parent / "drake-carry"  # as a user runs it
    done = subprocess.run([str(command), "walk-plan", "--path",
                           "straight", "--speed", "0.2", "--json"],
                          env={"PATH": "/usr/bin:/bin", "HOME": str(tmp_path)},
                          capture_output=True, text=True, check=True)
    assert json.loads(done.stdout.strip().splitlines()[-1])["max_step_m"] > 0


@pytest.mark.parametrize("fault, message", [("drop@1", "the name must be one of"),
                                            ("let-go", "give its onset")])
def test_a_bad_fault_exits_2_naming_it_and_writes_nothing(fault, message, tmp_path):
    html = tmp_path / "carry.html"
    result = run_cli("carry", "--fault", "push-robot@1", "--fault", fault, "--html", str(html))
    assert result.returncode == 2
    assert fault in result.stderr and message in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and not html.exists()
