import json
import subprocess
import sys

from tests.conftest import straight_poses, write_durations, write_mean_file


def run_report(data, out) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "drake_carry.cli", "report", "--data", str(data),
                           "--out", str(out), "--quick", "--json"], capture_output=True, text=True)


def test_quick_report_on_a_synthetic_folder(tmp_path):
    data = tmp_path / "data"
    data.mkdir()
    write_mean_file(data, "d1_p4_gris_1", straight_poses([0, 0, 0], [3, 0, 0]))
    write_mean_file(data, "d1_p4_gris_2", straight_poses([3, 0.1, 0], [0, 0.1, 0]))
    write_durations(data, {"d1_p4_gris_1": 8.0, "d1_p4_gris_2": 7.0})
    result = run_report(data, tmp_path / "report")
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout.strip().splitlines()[-1])
    page = (tmp_path / "report" / "report.md").read_text()
    assert "## Human-human study" in page and "## OC model against the measured means" in page
    assert "| d1_p4_gris | 0.100 | 0.000 |" in page  # forward vs reversed return: 0.1 m apart
    assert summary["sections"]["Human-human study (Sec. II-A)"]["symmetry_d_xy_mean"] < 0.101
    assert list((tmp_path / "report").glob("model_*.png"))


def test_a_folder_lacking_durations_marks_sections_unavailable(tmp_path):
    data = tmp_path / "data"
    data.mkdir()
    write_mean_file(data, "d1_p4_gris_1", straight_poses([0, 0, 0], [3, 0, 0]))
    result = run_report(data, tmp_path / "report")
    assert result.returncode == 0, result.stderr
    page = (tmp_path / "report" / "report.md").read_text()
    assert page.count("Unavailable:") >= 2
    assert "time_and_vel" in page
