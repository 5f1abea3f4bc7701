"""The simulation runner: the progress bar shows on a terminal only and changes nothing."""

import io

import numpy as np

from drake_carry.scenarios import runner
from drake_carry.scenarios.stand import StandScenario, build_stand_diagram


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_the_bar_shows_on_a_terminal_only(monkeypatch):
    monkeypatch.setattr(runner.sys, "stderr", io.StringIO())
    assert runner._progress_bar(1.0, progress=True) is None
    monkeypatch.setattr(runner.sys, "stderr", Terminal())
    assert runner._progress_bar(1.0, progress=False) is None
    bar = runner._progress_bar(1.0, progress=True)
    assert bar is not None
    bar.close()


def test_a_run_with_the_bar_logs_what_a_run_without_it_logs(monkeypatch):
    scenario = StandScenario(duration_s=0.5)
    quiet = runner.run(build_stand_diagram(scenario), scenario.duration_s)
    terminal = Terminal()
    monkeypatch.setattr(runner.sys, "stderr", terminal)
    shown = runner.run(build_stand_diagram(scenario), scenario.duration_s, progress=True)
    assert "0.5/0.5 sim s" in terminal.getvalue()
    np.testing.assert_array_equal(quiet.state, shown.state)
