"""run_sweep: rows in spec order, failed runs as rows, resume without recomputing."""

import pytest

from drake_carry.sweep.code_version import code_version
from drake_carry.sweep.engine import SerialEngine
from drake_carry.sweep.rows import RowFile, RunSpec
from drake_carry.sweep.sweep import run_sweep
from tests.sweep.workload import counted


def specs(folder, xs, **extra):
    return [RunSpec("counted", {"x": x, "folder": str(folder), **extra}) for x in xs]


def calls(folder) -> int:
    return len(list(folder.glob("call_*")))


def test_rows_hold_the_settings_the_metrics_and_the_errors_in_spec_order(tmp_path):
    result = run_sweep(counted, specs(tmp_path, [3, -1, 1]), SerialEngine())
    assert result.computed == 3
    first, failed, last = result.rows
    assert first["x"] == 3 and first["square"] == 9 and first["nested.half"] == 1.5
    assert first["fell"] is True and first["error"] == "" and first["run"] == "counted"
    assert failed["error"] == "ValueError: negative x -1 second line"
    assert "square" not in failed and last["square"] == 1
    assert first["version"] == code_version() and first["key"] == specs(tmp_path, [3])[0].key


def test_a_rerun_skips_the_finished_runs(tmp_path):
    out = tmp_path / "runs.csv"
    run_sweep(counted, specs(tmp_path, [1, 2]), SerialEngine(), out)
    assert calls(tmp_path) == 2
    result = run_sweep(counted, specs(tmp_path, [1, 2, 3]), SerialEngine(), out)
    assert calls(tmp_path) == 3 and result.computed == 1
    assert [row["square"] for row in result.rows] == [1, 4, 9]
    assert len(RowFile(out).rows) == 3


def test_a_row_an_earlier_version_of_the_code_computed_is_run_again(tmp_path):
    out = tmp_path / "runs.csv"
    run_sweep(counted, specs(tmp_path, [1, 2]), SerialEngine(), out)
    text = out.read_text()
    out.write_text(text.replace(code_version(), "0.1.0+000000000000", 1))  # row 1: other code
    result = run_sweep(counted, specs(tmp_path, [1, 2]), SerialEngine(), out)
    assert result.computed == 1 and calls(tmp_path) == 3
    assert [row["version"] for row in result.rows] == [code_version()] * 2
    assert len(RowFile(out).rows) == 3  # the old row is kept, the new one after it


def test_the_code_version_is_the_package_version_and_a_digest_of_its_files(monkeypatch):
    from drake_carry import __version__
    from drake_carry.sweep import code_version as module

    version, digest = code_version().split("+")
    assert version == __version__ and len(digest) == 12

    def versions_of(content: bytes) -> str:  # the package holding one file of `content`
        file = type("File", (), {"read_bytes": lambda self: content})()
        monkeypatch.setattr(module, "_files", lambda folder, prefix: [(prefix + "/f", file)])
        return module.code_version.__wrapped__()

    assert versions_of(b"a") == versions_of(b"a") != versions_of(b"b")


def test_an_interrupted_sweep_resumes_where_it_stopped(tmp_path):
    out = tmp_path / "runs.csv"
    with pytest.raises(KeyboardInterrupt):  # Ctrl-C during the third run
        run_sweep(counted, specs(tmp_path, [1, 2, 3, 4], stop=3), SerialEngine(), out)
    assert calls(tmp_path) == 2 and len(RowFile(out).rows) == 2
    result = run_sweep(counted, specs(tmp_path, [1, 2, 3, 4], stop=None), SerialEngine(), out)
    # the settings changed (stop), so these are other runs: all four again
    assert result.computed == 4
    resumed = run_sweep(counted, specs(tmp_path, [1, 2, 3, 4], stop=None), SerialEngine(), out)
    assert resumed.computed == 0 and calls(tmp_path) == 6
