import pytest

from drake_carry.scenarios import runner
from drake_carry.scenarios.stand import StandScenario, build_stand_diagram


def test_the_feet_carry_the_robots_weight_evenly_standing():
    sim = build_stand_diagram(StandScenario(duration_s=0.5), foot_forces=True)
    sensors = [s for s in sim.diagram.GetSystems() if type(s).__name__ == "FootForceSensor"]
    [sensor] = sensors
    assert sensor.get_input_port().get_name() == "contact_results"
    assert sensor.get_output_port().get_name() == "foot_fz" and sensor.get_output_port().size() == 2
    left, right = runner.run(sim, 0.5).foot_fz[:, -1]
    assert left + right == pytest.approx(90.27 * 9.81, rel=0.02)  # TALOS's weight, N
    assert left == pytest.approx(right, rel=0.1)  # half-sitting, symmetric
