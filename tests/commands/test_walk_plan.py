"""`drake-carry walk-plan` through the CLI entry point (only this subcommand loaded)."""

import json

import pytest

from drake_carry import cli
from drake_carry.commands.walk_plan import CSV_COLUMNS, REPORT_KEYS


@pytest.fixture
def run(monkeypatch, capsys):
    monkeypatch.setattr(cli, "COMMANDS", {"walk-plan": cli.COMMANDS["walk-plan"]})

    def _run(*args):
        status = cli.main(["walk-plan", *args])
        out = capsys.readouterr()
        return status, out.out, out.err
    return _run


def test_json_report_and_csv(run, tmp_path):
    path = tmp_path / "path.csv"
    path.write_text("t,x,y,theta\n0,0,0,0\n1,0.2,0,0\n2,0.4,0,0\n")
    csv = tmp_path / "plan.csv"
    status, out, _ = run("--path", str(path), "--speed", "0.2", "--config", "fast",
                         "--csv", str(csv), "--json")
    assert status == 0
    report = json.loads(out.strip().splitlines()[-1])
    assert set(REPORT_KEYS) <= set(report)
    assert report["sole_length_m"] == 0.2 and report["sole_width_m"] == 0.12
    lines = csv.read_text().splitlines()
    assert lines[0].split(",") == list(CSV_COLUMNS)
    first, second = (float(line.split(",")[0]) for line in lines[1:3])
    assert second - first == pytest.approx(0.001)


@pytest.mark.parametrize("args", [
    ("--path", "zigzag", "--speed", "0.2"),
    ("--path", "straight", "--speed", "-0.2"),
    ("--path", "straight", "--speed", "nan"),
    ("--path", "straight", "--speed", "0.2", "--config", "nope"),
])
def test_bad_input_exits_2_and_writes_nothing(run, tmp_path, args):
    csv = tmp_path / "plan.csv"
    status, _, err = run(*args, "--csv", str(csv), "--plots", str(tmp_path / "plots"))
    assert status == 2 and "error" in err
    assert not csv.exists() and not (tmp_path / "plots").exists()


def test_malformed_path_file_exits_2(run, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,x\n0,1\n")
    status, _, err = run("--path", str(bad), "--speed", "0.2")
    assert status == 2 and "missing columns" in err
