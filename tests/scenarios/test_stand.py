import numpy as np
import pytest

from drake_carry.scenarios import runner
from drake_carry.scenarios.stand import StandScenario, build_stand_diagram


def test_stands_for_two_seconds():
    result = runner.run(build_stand_diagram(StandScenario(duration_s=2.0), foot_forces=True), 2.0)
    assert not result.fell
    assert np.max(np.abs(result.pelvis_z - result.pelvis_z[0])) < 0.01
    assert result.qp_failures == 0
    assert result.foot_fz.sum(axis=0)[-1] == pytest.approx(90.27 * 9.81, rel=0.02)


def test_html_replay_is_written_self_contained_and_non_trivial(tmp_path):
    path = tmp_path / "stand.html"
    sim = build_stand_diagram(StandScenario(duration_s=0.3), html=True)
    result = runner.run(sim, 0.3, str(path))
    text = path.read_text()
    assert result.html_bytes == len(text.encode()) > 1_000_000  # the robot's meshes are inside
    assert "<html" in text.lower() and "animation" in text
    assert 'src="http' not in text  # nothing to fetch: opens with no server


@pytest.mark.slow
def test_recovers_from_a_30_newton_push_on_the_pelvis():
    scenario = StandScenario(duration_s=4.0, push_force_n=30.0, push_start_s=1.0)
    result = runner.run(build_stand_diagram(scenario), scenario.duration_s)
    assert not result.fell
    assert np.max(np.abs(result.pelvis_z - result.pelvis_z[0])) < 0.05
    base_xy = result.state[4:6]
    push = slice(1000, 1400)  # the push and the 0.2 s after it (1 kHz log)
    moved = np.abs(base_xy[0, push] - base_xy[0, push.start]).max()
    assert moved > 0.004  # it was pushed: 8x what it sways standing still (0.7 mm)
    assert np.linalg.norm(base_xy[:, -1] - base_xy[:, 0]) < 0.05  # back over its feet


def test_stand_rejects_a_non_positive_duration(capsys):
    from drake_carry.cli import main

    assert main(["stand", "--duration", "0", "--json"]) == 2
    assert "duration_s must exceed" in capsys.readouterr().err


def test_side_view_frames_a_path_from_its_right():
    from drake_carry.viz.replay import side_view

    camera, target = side_view([0.0, 0.0], [4.0, 0.0])
    assert target[:2] == pytest.approx([2.0, 0.0])
    assert camera[1] < -4.0 and camera[2] > target[2]  # right of a +x walk, above
    camera, _ = side_view([0.0, 0.0], [0.0, 4.0])
    assert camera[0] > 4.0  # right of a +y walk


def test_the_controller_in_a_second_process_gives_the_same_stand(monkeypatch):
    from drake_carry.cores import CONTROLLER_PROCESS_VARIABLE

    states = {}
    for choice in ("off", "on"):
        monkeypatch.setenv(CONTROLLER_PROCESS_VARIABLE, choice)
        sim = build_stand_diagram(StandScenario(duration_s=0.5))
        process = sim.controller.process
        assert (process is not None) == (choice == "on")
        if process is not None:
            process.wait_until_ready()  # else this process solves until it is
        states[choice] = runner.run(sim, 0.5).state
        if process is not None:
            assert process.requests >= 500  # one a tick
            assert not process.alive and not process.ready  # the run stopped it
    np.testing.assert_array_equal(states["off"], states["on"])
    again = runner.run(sim, 0.5).state  # the same Simulation again: solved in this process
    np.testing.assert_array_equal(again, states["on"])
