"""`drake-carry sweep`: a bad grid exits 2 naming the key; a sweep resumes after Ctrl-C
without redoing its finished runs, and writes its summary."""

import json
import subprocess
import sys

import pytest

from drake_carry.cli import main
from tests.conftest import interrupted_cli

# Three stands of 1 simulated second, pushed from 0.5 s (a few seconds each).
STANDS = ("scenario: stand\ngrid:\n  duration_s: [1.0]\n  push_start_s: [0.5]\n"
          "  push_force_n: [0.0, 30.0, 60.0]\n")


def grid_file(tmp_path, text: str):
    path = tmp_path / "grid.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("text, key", [
    ("scenario: stand\ngrid:\n  push_force: [1.0]\n", "push_force"),
    ("scenario: stand\ngrid:\n  push_force_n: []\n", "push_force_n"),
    ("scenario: walk\ngrid:\n  speed_mps: [fast]\n", "speed_mps"),
])
def test_a_bad_grid_exits_2_naming_the_key_and_writes_nothing(tmp_path, capsys, text, key):
    out = tmp_path / "out" / "runs.csv"
    assert main(["sweep", str(grid_file(tmp_path, text)), "--out", str(out), "--quiet"]) == 2
    error = capsys.readouterr().err
    assert key in error and error.count("\n") == 1
    assert not (tmp_path / "out").exists()


def sweep(grid, out) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "drake_carry.cli", "sweep", str(grid),
                           "--out", str(out), "--workers", "1", "--json", "--quiet"],
                          capture_output=True, text=True, timeout=300)


@pytest.mark.slow
def test_a_sweep_resumes_after_ctrl_c_and_writes_its_summary(tmp_path):
    grid, out = grid_file(tmp_path, STANDS), tmp_path / "runs.csv"
    interrupted_cli(["sweep", str(grid), "--out", str(out), "--workers", "1"], out, 2, 120)
    done = len(out.read_text().splitlines()) - 1
    assert 1 <= done < 3
    resumed = sweep(grid, out)
    assert resumed.returncode == 0, resumed.stderr
    report = json.loads(resumed.stdout.strip().splitlines()[-1])
    assert report["runs"] == 3 and report["computed"] == 3 - done and report["failed"] == 0
    assert len(out.read_text().splitlines()) == 4
    summary = (tmp_path / "runs.md").read_text()
    assert "| push_force_n | runs | failed | falls |" in summary
    assert (tmp_path / "runs.png").stat().st_size > 10_000
