import os

import pytest

from drake_carry import cores
from drake_carry.errors import BadInput


@pytest.mark.parametrize("value, available, wanted", [
    ("off", 8, False), ("on", 1, True), ("auto", 2, True), ("auto", 1, False),
    (" AUTO ", 4, True)])
def test_the_variable_chooses_where_the_controller_solves(monkeypatch, value, available,
                                                           wanted):
    monkeypatch.setenv(cores.CONTROLLER_PROCESS_VARIABLE, value)
    monkeypatch.setattr(cores, "cores_available", lambda: available)
    assert cores.controller_in_own_process() is wanted


def test_unset_the_api_solves_in_process(monkeypatch):
    monkeypatch.delenv(cores.CONTROLLER_PROCESS_VARIABLE, raising=False)
    assert cores.controller_in_own_process() is False


def test_another_value_is_bad_input_naming_the_variable(monkeypatch):
    monkeypatch.setenv(cores.CONTROLLER_PROCESS_VARIABLE, "yes")
    with pytest.raises(BadInput, match="DRAKE_CARRY_CONTROLLER_PROCESS='yes'.*off, on, auto"):
        cores.controller_in_own_process()


def test_the_command_line_defaults_to_auto_and_a_bad_value_exits_2_first(monkeypatch, capsys):
    from drake_carry.cli import main

    monkeypatch.delenv(cores.CONTROLLER_PROCESS_VARIABLE)
    assert main(["stand", "--duration", "0.1"]) == 2  # too short: bad input
    assert os.environ[cores.CONTROLLER_PROCESS_VARIABLE] == "auto"
    monkeypatch.setenv(cores.CONTROLLER_PROCESS_VARIABLE, "sometimes")
    assert main(["stand", "--duration", "0.1"]) == 2
    assert "DRAKE_CARRY_CONTROLLER_PROCESS='sometimes'" in capsys.readouterr().err
