"""Every script in examples/ runs to the end (shortened by EXAMPLE_DURATION_S = 1 s) and
prints what it promises."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _carry(stdout: str, out: Path) -> None:
    metrics = dict(line.split(": ", 1) for line in stdout.strip().splitlines())
    assert metrics["fell"] == "False" and metrics["phases"].startswith("[{'name': 'reach'")
    assert metrics["table_start"].startswith("[0.81")  # standing in front of TALOS
    assert (out / "carry_from_python.html").stat().st_size > 1_000_000


def _predict(stdout: str, out: Path) -> None:
    assert "(OK, 0 failures)" in stdout
    rows = re.findall(r"t = (\S+) s\s+x, y, theta = +(\S+) m", stdout)
    assert len(rows) >= 5 and float(rows[-1][1]) > float(rows[0][1]) + 0.5  # it goes on ahead


def _controller(stdout: str, out: Path) -> None:
    height, failures = re.search(r"height (\S+) m; (\d+) QP failures", stdout).groups()
    assert float(height) > 0.8 and failures == "0"  # standing, walking


CHECKS = {"carry_from_python.py": _carry, "predict_table.py": _predict,
          "controller_in_your_diagram.py": _controller}


def test_every_example_is_checked():
    assert set(CHECKS) == {p.name for p in EXAMPLES.glob("*.py")}


@pytest.mark.parametrize("script", sorted(CHECKS))
def test_the_example_runs_and_prints_its_result(script, tmp_path):
    done = subprocess.run([sys.executable, str(EXAMPLES / script), str(tmp_path)], cwd=tmp_path,
                          env={**os.environ, "EXAMPLE_DURATION_S": "1.0"},
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    CHECKS[script](done.stdout, tmp_path)
